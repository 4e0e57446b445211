// Tests of src/util: random streams and the MuJoCo handlers.
#include <doctest/doctest.h>

#include <set>

#include "util/rng.h"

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
