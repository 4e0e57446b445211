// Errors at the program's boundary: one line that names the file/flag/field and what was expected.
#pragma once
#include <cstdio>
#include <stdexcept>
#include <string>

namespace util {

// An input error (bad flag, config value, model file, checkpoint): main prints what() on one line
// and exits with a non-zero code; nothing inside catches it.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& msg) : std::runtime_error(msg) {}
};

// printf-style formatting into a std::string (one line, no trailing newline)
template <typename... Args>
std::string fmt(const char* f, Args... args) {
  int n = std::snprintf(nullptr, 0, f, args...);
  std::string s(n > 0 ? n : 0, '\0');
  if (n > 0) std::snprintf(s.data(), n + 1, f, args...);
  return s;
}

// throw util::Error with a formatted message
template <typename... Args>
[[noreturn]] void fail(const char* f, Args... args) {
  throw Error(fmt(f, args...));
}

}  // namespace util

// internal invariant (not user input): always checked, also in Release builds
#define PACO_CHECK(cond, msg)                                                                \
  do {                                                                                       \
    if (!(cond)) {                                                                           \
      std::fprintf(stderr, "paco_mt10: internal check failed at %s:%d: %s (%s)\n", __FILE__, \
                   __LINE__, #cond, msg);                                                    \
      std::abort();                                                                          \
    }                                                                                        \
  } while (0)
