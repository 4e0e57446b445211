// The checkpoint container: one binary file of named sections, checked by CRC-32C.
// Layout (little-endian):
//   header: magic "PACOCKPT" (8), u32 version, u32 section count, u64 env_steps, u64 updates,
//           u64 config hash
//   per section: u32 name length, name bytes, u64 data length, data bytes
//   trailer: u64 total length of everything before the trailer, u32 CRC-32C of it, magic "END!"
// Written atomically: DIR/ckpt-<env_steps>.bin.tmp, fsync, rename to ckpt-<env_steps>.bin, fsync the
// folder, then DIR/latest (a text file holding the file name) is replaced the same way.
#pragma once
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace app {

// appends plain values and arrays to a byte buffer (one section's content)
class ByteWriter {
 public:
  template <typename T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable<T>::value, "plain values only");
    raw(&v, sizeof v);
  }
  template <typename T>
  void put_array(const T* p, size_t n) {
    static_assert(std::is_trivially_copyable<T>::value, "plain values only");
    put<uint64_t>(n);
    raw(p, n * sizeof(T));
  }
  template <typename T>
  void put_vector(const std::vector<T>& v) { put_array(v.data(), v.size()); }
  void put_string(const std::string& s) { put_array(s.data(), s.size()); }
  void raw(const void* p, size_t n) {
    size_t at = buf_.size();
    buf_.resize(at + n);
    if (n) std::memcpy(buf_.data() + at, p, n);
  }
  std::vector<uint8_t>& bytes() { return buf_; }

 private:
  std::vector<uint8_t> buf_;
};

// reads back what ByteWriter wrote; any overrun or size mismatch is a util::Error naming `what`
class ByteReader {
 public:
  ByteReader(const uint8_t* p, size_t n, std::string what) : p_(p), end_(p + n), what_(std::move(what)) {}
  template <typename T>
  T get() {
    T v;
    raw(&v, sizeof v);
    return v;
  }
  // read an array whose length must be exactly n
  template <typename T>
  void get_array(T* p, size_t n) {
    uint64_t m = get<uint64_t>();
    if (m != n) mismatch(m, n);
    raw(p, n * sizeof(T));
  }
  template <typename T>
  void get_vector(std::vector<T>& v) {
    uint64_t m = get<uint64_t>();
    if (m > (uint64_t)(end_ - p_) / (sizeof(T) ? sizeof(T) : 1)) overrun();
    v.resize(m);
    raw(v.data(), m * sizeof(T));
  }
  std::string get_string() {
    std::vector<char> v;
    get_vector(v);
    return std::string(v.begin(), v.end());
  }
  void raw(void* p, size_t n);
  bool done() const { return p_ == end_; }
  // fail unless every byte was read
  void expect_done() const;

 private:
  [[noreturn]] void overrun() const;
  [[noreturn]] void mismatch(uint64_t got, uint64_t want) const;
  const uint8_t* p_;
  const uint8_t* end_;
  std::string what_;
};

// the header values of a checkpoint
struct CheckpointHeader {
  uint32_t version = 1;
  uint64_t env_steps = 0;
  uint64_t updates = 0;
  uint64_t config_hash = 0;
};

// builds a checkpoint in memory section by section, then writes it atomically
class CheckpointWriter {
 public:
  CheckpointHeader header;
  // add a section (the name must be unique)
  void add(const std::string& name, std::vector<uint8_t> data);
  ByteWriter& section(const std::string& name);  // add an empty section and fill it in place
  // write atomically to `path` (via path.tmp + fsync + rename + folder fsync)
  void write(const std::string& path);

 private:
  std::vector<std::pair<std::string, ByteWriter>> sections_;
};

// a loaded, verified checkpoint
class CheckpointReader {
 public:
  // read and verify the whole file; a truncated or corrupted file is a one-line util::Error
  explicit CheckpointReader(const std::string& path);
  CheckpointHeader header;
  bool has(const std::string& name) const;
  ByteReader section(const std::string& name) const;  // fails if missing
  std::string section_bytes(const std::string& name) const;  // a section's raw bytes
  std::vector<std::string> names() const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<uint8_t> file_;
  struct Span { std::string name; size_t at, len; };
  std::vector<Span> spans_;
};

// ---- the checkpoint folder RUN/ckpt ----

// file name for a step: ckpt-000001500000.bin (zero-padded so names sort by step)
std::string checkpoint_name(uint64_t env_steps);
// atomically point DIR/latest at `name`
void write_latest(const std::string& dir, const std::string& name);
// the path DIR/latest points at ("" if there is no latest file)
std::string read_latest(const std::string& dir);
// every ckpt-*.bin in DIR, sorted by step (oldest first)
std::vector<std::string> list_checkpoints(const std::string& dir);
// delete all but the newest `keep` checkpoints (never the one `latest` names)
void prune_checkpoints(const std::string& dir, int keep);

// atomic whole-file write (tmp + fsync + rename + folder fsync)
void write_file_atomic(const std::string& path, const void* data, size_t n);

// fail (one line naming `what` and the path) unless a result file can be written at path: its
// folder exists and is writable, and path is not a folder. Called before a long computation, so
// that a typo in --json does not cost the run.
void check_output_path(const std::string& path, const char* what);

}  // namespace app
