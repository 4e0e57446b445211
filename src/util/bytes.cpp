// Bounds-checked reads of what ByteWriter wrote.
#include "util/bytes.h"

#include "util/error.h"

namespace util {

// ---- byte reader ----

void ByteReader::raw(void* p, size_t n) {
  if ((size_t)(end_ - p_) < n) overrun();
  if (n) std::memcpy(p, p_, n);
  p_ += n;
}
void ByteReader::overrun() const {
  fail("%s: section ends early (checkpoint written by another version?)", what_.c_str());
}
void ByteReader::mismatch(uint64_t got, uint64_t want) const {
  fail("%s: array of %llu values where %llu were expected (different config?)", what_.c_str(),
       (unsigned long long)got, (unsigned long long)want);
}
void ByteReader::expect_done() const {
  if (p_ != end_)
    fail("%s: %zu unread bytes at the end of the section (different version?)", what_.c_str(),
         (size_t)(end_ - p_));
}

}  // namespace util
