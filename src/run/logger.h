// The run folder's logs: train.csv, eval.csv, eval.jsonl and the TensorBoard event file.
// Resume rule: a checkpoint stores the byte length of every log file at the moment it was written;
// resuming truncates each file back to that length, so rows written after the checkpoint (by the
// run that was killed) are dropped and then written again by the continuation: no row is lost or
// duplicated.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "run/checkpoint.h"
#include "run/tensorboard.h"

namespace app {

// one CSV file with a fixed header
class CsvFile {
 public:
  ~CsvFile();
  // create with a header, or (append) reopen an existing file whose header must match
  void open(const std::string& path, const std::vector<std::string>& columns, bool append);
  void row(const std::vector<double>& values);  // one value per column
  void flush();
  void close();
  const std::vector<std::string>& columns() const { return columns_; }

 private:
  std::FILE* f_ = nullptr;
  std::string path_;
  std::vector<std::string> columns_;
};

// byte lengths of the log files at a checkpoint
struct LogPositions {
  uint64_t train_csv = 0, eval_csv = 0, eval_jsonl = 0, events_jsonl = 0, tb = 0;
  std::string tb_name;  // the event file's name inside RUN/tb ("" if none)
  void save(util::ByteWriter& w) const;
  void load(util::ByteReader& r);
};

// every log of one run folder
class RunLogs {
 public:
  // open the logs of `run_dir`; with `resume` the files are first truncated to `at`
  void open(const std::string& run_dir, const std::vector<std::string>& train_columns,
            const std::vector<std::string>& eval_columns, bool tensorboard, bool resume,
            const LogPositions& at);
  void train_row(const std::vector<double>& v) { train_.row(v); }
  void eval_row(const std::vector<double>& v) { eval_.row(v); }
  void eval_json(const nlohmann::json& j);
  // one loss-maskout / w-reset event (a task whose J passed the threshold) as a line of
  // events.jsonl
  void event_json(const nlohmann::json& j);
  void scalar(const std::string& tag, int64_t step, float value);
  // push written rows to the files (so a running job can be watched; resume still truncates to
  // the checkpoint's positions)
  void flush();
  // flush everything and return the current byte lengths
  LogPositions positions();
  void close();

 private:
  std::string dir_;
  CsvFile train_, eval_;
  std::FILE* jsonl_ = nullptr;
  std::FILE* events_ = nullptr;  // events.jsonl
  TensorBoardWriter tb_;
  std::string tb_name_;
};

// a new run folder name: runs/<YYYYmmdd-HHMMSS>-<preset>-s<seed>
std::string default_run_dir(const std::string& preset, int64_t seed);
uint64_t file_size(const std::string& path);  // 0 if missing
// cut a file to `size` bytes (it must be at least that long)
void truncate_file(const std::string& path, uint64_t size);
// fflush f (written as path); a failed write (a full disk, a file size limit) is one line that
// names the file and says the run can be resumed from its last checkpoint
void flush_or_fail(std::FILE* f, const std::string& path);

}  // namespace app
