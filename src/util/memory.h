// A process-wide memory budget for the big buffers. Every util::AlignedAllocator allocation (all
// FloatBuffer / Bf16Buffer: parameters, gradients, Adam moments, composed weights, activations,
// the update's batch workspace) and the replay ring are charged against the memory that was
// available when the budget was first used (MemAvailable of /proc/meminfo). A configuration that
// cannot fit then fails while it is being built, with one line, before its pages are touched —
// instead of being killed by the kernel's OOM killer seconds or hours later. Small allocations
// (std::string, MuJoCo's model and data) are not charged; the budget keeps a margin for them.
#pragma once
#include <cstddef>
#include <cstdint>

namespace util {

// charge `bytes` to the budget; over budget: util::Error naming `what`, the sizes and what to
// lower
void charge_memory(size_t bytes, const char* what = "a buffer");
// give `bytes` back (what an earlier charge_memory took)
void release_memory(size_t bytes) noexcept;

// bytes charged now, and the budget (MemAvailable at first use minus a margin)
size_t memory_charged() noexcept;
size_t memory_budget() noexcept;
// replace the budget (tests); 0 restores the machine's
void set_memory_budget(size_t bytes) noexcept;

// an RAII charge for storage that is not an AlignedAllocator vector (the replay ring)
class MemoryCharge {
 public:
  MemoryCharge() = default;
  MemoryCharge(size_t bytes, const char* what) : bytes_(bytes) { charge_memory(bytes, what); }
  MemoryCharge(const MemoryCharge&) = delete;
  MemoryCharge& operator=(const MemoryCharge&) = delete;
  MemoryCharge(MemoryCharge&& o) noexcept : bytes_(o.bytes_) { o.bytes_ = 0; }
  MemoryCharge& operator=(MemoryCharge&& o) noexcept {
    if (this != &o) {
      release_memory(bytes_);
      bytes_ = o.bytes_;
      o.bytes_ = 0;
    }
    return *this;
  }
  ~MemoryCharge() { release_memory(bytes_); }
  size_t bytes() const { return bytes_; }

 private:
  size_t bytes_ = 0;
};

}  // namespace util
