// The one binary serialiser: plain values, arrays and strings appended to a byte buffer and read
// back with length and overrun checks. Checkpoint sections of the agent, the replay, the envs and
// the trainer are all written with it.
#pragma once
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace util {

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
  void put_vector(const std::vector<T>& v) {
    put_array(v.data(), v.size());
  }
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
  ByteReader(const uint8_t* p, size_t n, std::string what)
      : p_(p), end_(p + n), what_(std::move(what)) {}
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

}  // namespace util
