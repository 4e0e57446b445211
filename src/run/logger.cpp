// CSV, JSONL and TensorBoard logs of a run folder, with truncate-on-resume.
#include "run/logger.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sys/time.h>

#include "util/error.h"
#include "util/bytes.h"
#include "util/fs.h"

namespace app {

// ---- files ----

uint64_t file_size(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 ? (uint64_t)st.st_size : 0;
}

void truncate_file(const std::string& path, uint64_t size) {
  if (!util::file_exists(path)) {
    if (size == 0) return;
    util::fail("%s: missing, but the checkpoint expects %llu bytes of log", path.c_str(),
               (unsigned long long)size);
  }
  if (file_size(path) < size)
    util::fail("%s: shorter (%llu bytes) than at the checkpoint (%llu): log was cut?", path.c_str(),
               (unsigned long long)file_size(path), (unsigned long long)size);
  if (::truncate(path.c_str(), (off_t)size) != 0)
    util::fail("%s: cannot truncate (%s)", path.c_str(), std::strerror(errno));
}

std::string default_run_dir(const std::string& preset, int64_t seed) {
  std::time_t now = std::time(nullptr);
  char ts[32];
  std::strftime(ts, sizeof ts, "%Y%m%d-%H%M%S", std::localtime(&now));
  std::string base = util::fmt("runs/%s-%s-s%lld", ts, preset.c_str(), (long long)seed);
  // two runs started in the same second get distinct folders
  std::string dir = base;
  for (int i = 2; util::file_exists(dir); ++i) dir = util::fmt("%s-%d", base.c_str(), i);
  return dir;
}

void flush_or_fail(std::FILE* f, const std::string& path) {
  if (!f) return;
  if (std::fflush(f) != 0 || std::ferror(f))
    util::fail(
        "%s: write failed (%s); the run stops here and resumes from its last checkpoint "
        "(--resume) once the file can be written",
        path.c_str(), std::strerror(errno));
}

// ---- CSV ----

CsvFile::~CsvFile() { close(); }

static std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

void CsvFile::open(const std::string& path, const std::vector<std::string>& columns, bool append) {
  close();
  path_ = path;
  columns_ = columns;
  std::string header = join(columns);
  if (append && file_size(path) > 0) {
    std::ifstream in(path);
    std::string first;
    std::getline(in, first);
    if (first != header)
      util::fail("%s: columns differ from this build's (%s...)", path.c_str(),
                 header.substr(0, 40).c_str());
    f_ = std::fopen(path.c_str(), "a");
  } else {
    f_ = std::fopen(path.c_str(), "w");
    if (f_) std::fprintf(f_, "%s\n", header.c_str());
  }
  if (!f_) util::fail("%s: cannot open for writing", path.c_str());
}

void CsvFile::row(const std::vector<double>& values) {
  PACO_CHECK(values.size() == columns_.size(), "csv row width differs from its header");
  for (size_t i = 0; i < values.size(); ++i) {
    // integers print without a decimal point; the rest with round-trip precision
    double v = values[i];
    if (v == (double)(int64_t)v && std::abs(v) < 1e15)
      std::fprintf(f_, "%s%lld", i ? "," : "", (long long)v);
    else
      std::fprintf(f_, "%s%.9g", i ? "," : "", v);
  }
  std::fputc('\n', f_);
}

void CsvFile::flush() { flush_or_fail(f_, path_); }
void CsvFile::close() {
  if (f_) std::fclose(f_);
  f_ = nullptr;
}

// ---- positions ----

void LogPositions::save(util::ByteWriter& w) const {
  w.put(train_csv);
  w.put(eval_csv);
  w.put(eval_jsonl);
  w.put(events_jsonl);
  w.put(tb);
  w.put_string(tb_name);
}

void LogPositions::load(util::ByteReader& r) {
  train_csv = r.get<uint64_t>();
  eval_csv = r.get<uint64_t>();
  eval_jsonl = r.get<uint64_t>();
  events_jsonl = r.get<uint64_t>();
  tb = r.get<uint64_t>();
  tb_name = r.get_string();
}

// ---- run logs ----

void RunLogs::open(const std::string& run_dir, const std::vector<std::string>& train_columns,
                   const std::vector<std::string>& eval_columns, bool tensorboard, bool resume,
                   const LogPositions& at) {
  dir_ = run_dir;
  if (resume) {
    truncate_file(dir_ + "/train.csv", at.train_csv);
    truncate_file(dir_ + "/eval.csv", at.eval_csv);
    truncate_file(dir_ + "/eval.jsonl", at.eval_jsonl);
    truncate_file(dir_ + "/events.jsonl", at.events_jsonl);
    if (!at.tb_name.empty()) truncate_file(dir_ + "/tb/" + at.tb_name, at.tb);
  }
  train_.open(dir_ + "/train.csv", train_columns, resume);
  eval_.open(dir_ + "/eval.csv", eval_columns, resume);
  jsonl_ = std::fopen((dir_ + "/eval.jsonl").c_str(), resume ? "a" : "w");
  if (!jsonl_) util::fail("%s/eval.jsonl: cannot open for writing", dir_.c_str());
  events_ = std::fopen((dir_ + "/events.jsonl").c_str(), resume ? "a" : "w");
  if (!events_) util::fail("%s/events.jsonl: cannot open for writing", dir_.c_str());
  if (tensorboard) {
    util::make_dirs(dir_ + "/tb");
    tb_name_ = (resume && !at.tb_name.empty()) ? at.tb_name : tensorboard_file_name();
    tb_.open(dir_ + "/tb/" + tb_name_);
  }
}

// one JSON record as a line (eval.jsonl, events.jsonl)
static void json_line(std::FILE* f, const nlohmann::json& j) {
  const std::string s = j.dump();
  std::fprintf(f, "%s\n", s.c_str());
}

void RunLogs::eval_json(const nlohmann::json& j) { json_line(jsonl_, j); }
void RunLogs::event_json(const nlohmann::json& j) { json_line(events_, j); }

void RunLogs::scalar(const std::string& tag, int64_t step, float value) {
  if (!tb_.is_open()) return;
  timeval tv;
  gettimeofday(&tv, nullptr);
  tb_.scalar(tag, step, value, tv.tv_sec + 1e-6 * tv.tv_usec);
}

void RunLogs::flush() {
  train_.flush();
  eval_.flush();
  flush_or_fail(jsonl_, dir_ + "/eval.jsonl");
  flush_or_fail(events_, dir_ + "/events.jsonl");
  tb_.flush();
}

LogPositions RunLogs::positions() {
  flush();
  LogPositions p;
  p.train_csv = file_size(dir_ + "/train.csv");
  p.eval_csv = file_size(dir_ + "/eval.csv");
  p.eval_jsonl = file_size(dir_ + "/eval.jsonl");
  p.events_jsonl = file_size(dir_ + "/events.jsonl");
  p.tb_name = tb_.is_open() ? tb_name_ : "";
  p.tb = p.tb_name.empty() ? 0 : file_size(dir_ + "/tb/" + tb_name_);
  return p;
}

void RunLogs::close() {
  positions();
  train_.close();
  eval_.close();
  if (jsonl_) std::fclose(jsonl_);
  jsonl_ = nullptr;
  if (events_) std::fclose(events_);
  events_ = nullptr;
  tb_.close();
}

}  // namespace app
