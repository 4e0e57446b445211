#include "util/memory.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstring>

#include "util/error.h"

namespace util {

namespace {

std::atomic<size_t> g_charged{0};
std::atomic<size_t> g_budget{0};  // 0: not yet read from the machine

// MemAvailable of /proc/meminfo in bytes; physical memory where that cannot be read
size_t machine_available() {
  size_t kb = 0;
  if (FILE* f = std::fopen("/proc/meminfo", "r")) {
    char line[256];
    while (std::fgets(line, sizeof line, f)) {
      unsigned long long v = 0;
      if (std::sscanf(line, "MemAvailable: %llu kB", &v) == 1) {
        kb = (size_t)v;
        break;
      }
    }
    std::fclose(f);
  }
  if (kb > 0) return kb * 1024;
  long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? (size_t)pages * (size_t)page : (size_t)1 << 40;
}

// the machine's budget: what was available, less 5 % (at least 256 MiB) for everything uncharged
size_t machine_budget() {
  size_t avail = machine_available();
  size_t margin = avail / 20 > ((size_t)256 << 20) ? avail / 20 : (size_t)256 << 20;
  return avail > 2 * margin ? avail - margin : avail / 2;
}

double gib(size_t b) { return (double)b / (double)(1ull << 30); }

}  // namespace

size_t memory_budget() noexcept {
  size_t b = g_budget.load(std::memory_order_relaxed);
  if (b == 0) {
    size_t m = machine_budget();
    size_t expected = 0;
    g_budget.compare_exchange_strong(expected, m);
    b = g_budget.load(std::memory_order_relaxed);
  }
  return b;
}

void set_memory_budget(size_t bytes) noexcept {
  g_budget.store(bytes ? bytes : machine_budget(), std::memory_order_relaxed);
}

size_t memory_charged() noexcept { return g_charged.load(std::memory_order_relaxed); }

void charge_memory(size_t bytes, const char* what) {
  size_t budget = memory_budget();
  size_t before = g_charged.fetch_add(bytes, std::memory_order_relaxed);
  if (before + bytes > budget || before + bytes < before) {
    g_charged.fetch_sub(bytes, std::memory_order_relaxed);
    fail(
        "not enough memory: %s of %.2f GiB on top of the %.2f GiB already allocated exceeds "
        "the %.2f GiB this machine had available (lower sac.replay_capacity, sac.hidden, sac.K "
        "or sac.batch_per_task)",
        what, gib(bytes), gib(before), gib(budget));
  }
}

void release_memory(size_t bytes) noexcept {
  g_charged.fetch_sub(bytes, std::memory_order_relaxed);
}

}  // namespace util
