// A dependency-free TensorBoard event file writer for scalars, and a reader that checks every
// record's CRC and decodes the tags (used by tests and `paco_mt10` tools). Format: TFRecord framing
// (u64 length, masked CRC-32C of the length, data, masked CRC-32C of the data) around hand-encoded
// protobuf Event{1 wall_time double, 2 step int64, 3 file_version string, 5 summary Summary},
// Summary{1 repeated Value}, Value{1 tag string, 2 simple_value float}.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace app {

// TFRecord's mask of a CRC
uint32_t masked_crc32c(const void* data, size_t n);

// appends scalar events to RUN/tb/events.out.tfevents.<secs>.<host>
class TensorBoardWriter {
 public:
  TensorBoardWriter() = default;
  ~TensorBoardWriter();
  // open `path` for appending; a new (empty) file gets the file_version record first
  void open(const std::string& path);
  bool is_open() const { return f_ != nullptr; }
  void scalar(const std::string& tag, int64_t step, float value, double wall_time);
  void flush();
  void close();
  const std::string& path() const { return path_; }

 private:
  void write_record(const std::string& payload);
  std::FILE* f_ = nullptr;
  std::string path_;
};

// one decoded event
struct TbEvent {
  double wall_time = 0;
  int64_t step = 0;
  std::string file_version;       // only in the first record
  std::vector<std::string> tags;  // summary values
  std::vector<float> values;
};

// read and check every record of an event file; throws util::Error naming the file and the byte
// offset of the first bad record (length CRC, data CRC, truncation, or malformed protobuf)
std::vector<TbEvent> read_tensorboard(const std::string& path);

// the events.out.tfevents.* file name for now and this host
std::string tensorboard_file_name();

}  // namespace app
