// Tests of src/util: random streams, the MuJoCo handlers, CRC-32C, median.
#include <doctest/doctest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "util/aligned.h"
#include "util/crc32c.h"
#include "util/error.h"
#include "util/memory.h"
#include "util/rng.h"
#include "util/stats.h"

TEST_CASE("rng streams: same seed and name give the same sequence, others differ") {
  util::Rng a = util::Rng::stream(7, "env", 3), b = util::Rng::stream(7, "env", 3);
  util::Rng c = util::Rng::stream(7, "env", 4), d = util::Rng::stream(8, "env", 3);
  util::Rng e = util::Rng::stream(7, "eval", 3);
  for (int i = 0; i < 100; ++i) CHECK(a.next() == b.next());
  std::set<uint64_t> firsts{a.next(), c.next(), d.next(), e.next()};
  CHECK(firsts.size() == 4);
}

TEST_CASE("rng uniform and normal moments") {
  util::Rng r = util::Rng::stream(1, "moments");
  double su = 0, sn = 0, sn2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    double u = r.uniform();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    su += u;
    double z = r.normal();
    sn += z;
    sn2 += z * z;
  }
  CHECK(su / n == doctest::Approx(0.5).epsilon(0.01));
  CHECK(sn / n == doctest::Approx(0.0).epsilon(0.01));
  CHECK(sn2 / n == doctest::Approx(1.0).epsilon(0.01));
}

TEST_CASE("rng normal_fill: standard normal moments, pairs uncorrelated, odd lengths, repeatable") {
  const int n = 200001;  // odd: the last pair keeps only its cosine
  std::vector<float> z(n);
  util::Rng r = util::Rng::stream(2, "fill");
  r.normal_fill(z.data(), z.size());
  double s = 0, s2 = 0, s4 = 0, pair = 0;
  for (int i = 0; i < n; ++i) {
    s += z[i];
    s2 += (double)z[i] * z[i];
    s4 += (double)z[i] * z[i] * z[i] * z[i];
    if (i % 2 == 1) pair += (double)z[i - 1] * z[i];
  }
  CHECK(std::fabs(s / n) < 0.01);
  CHECK(s2 / n == doctest::Approx(1.0).epsilon(0.01));
  CHECK(s4 / n == doctest::Approx(3.0).epsilon(0.03));  // a Gaussian's kurtosis
  CHECK(std::fabs(pair / (n / 2)) < 0.01);              // cos and sin of one pair: uncorrelated
  std::vector<float> again(n);
  util::Rng r2 = util::Rng::stream(2, "fill");
  r2.normal_fill(again.data(), again.size());
  CHECK(again == z);
}

// ---- the memory budget (util/memory.h) ----

TEST_CASE("memory budget: aligned buffers and charges count exactly, over budget is one error") {
  const size_t base = util::memory_charged();
  {
    util::FloatBuffer a(1000, 0.f);
    util::Bf16Buffer b(300, 0);
    CHECK(util::memory_charged() == base + 1000 * sizeof(float) + 300 * sizeof(uint16_t));
    util::MemoryCharge c(12345, "a test charge");
    CHECK(util::memory_charged() == base + 4000 + 600 + 12345);
    // a move hands the charge over (released once)
    util::MemoryCharge d(std::move(c));
    CHECK(c.bytes() == 0);
    CHECK(d.bytes() == 12345);
    CHECK(util::memory_charged() == base + 4000 + 600 + 12345);
  }
  CHECK(util::memory_charged() == base);

  // a small budget: what exceeds it throws util::Error naming it, and nothing stays charged
  util::set_memory_budget(base + (1 << 20));
  util::FloatBuffer fits(1000, 0.f);
  std::string msg;
  try {
    util::FloatBuffer too_big((size_t)1 << 20, 0.f);  // 4 MiB
  } catch (const util::Error& e) {
    msg = e.what();
  }
  CHECK(msg.find("not enough memory: a buffer of ") == 0);
  msg.clear();
  try {
    util::MemoryCharge c((size_t)2 << 20, "the test's ring");
  } catch (const util::Error& e) {
    msg = e.what();
  }
  CHECK(msg.find("not enough memory: the test's ring") == 0);
  CHECK(util::memory_charged() == base + 1000 * sizeof(float));
  util::set_memory_budget(0);  // the machine's again
  CHECK(util::memory_budget() > ((size_t)256 << 20));
}

TEST_CASE("crc32c: known vectors, fast path equals the reference") {
  // the RFC 3720 check value of "123456789"
  CHECK(util::crc32c("123456789", 9) == 0xE3069283u);
  CHECK(util::crc32c_reference("123456789", 9) == 0xE3069283u);
  std::string s;
  for (int i = 0; i < 1000; ++i) s.push_back((char)(i * 37 + 11));
  for (size_t n : {0, 1, 7, 8, 9, 63, 1000})
    CHECK(util::crc32c(s.data(), n) == util::crc32c_reference(s.data(), n));
  // chaining two halves equals one call
  CHECK(util::crc32c(s.data() + 500, 500, util::crc32c(s.data(), 500)) ==
        util::crc32c(s.data(), 1000));
}

TEST_CASE("median: odd and even counts, unsorted input, none") {
  CHECK(util::median({0.03, 0.01, 0.02}) == 0.02);
  CHECK(util::median({0.04, 0.01, 0.03, 0.02}) == doctest::Approx(0.025).epsilon(1e-15));
  CHECK(util::median({5.0}) == 5.0);
  CHECK(util::median({}) == 0.0);
}
