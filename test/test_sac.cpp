// Tests of src/sac: the replay (grouping, ring wrap-around, sampling determinism, save/load) and
// finite-difference checks of the SAC losses' gradients.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "sac/losses.h"
#include "sac/replay.h"
#include "util/error.h"

namespace {

// a transition whose every value encodes (task, serial) so rows can be recognised after sampling
void make_row(int task, int serial, int obs_dim, int act_dim, std::vector<float>& o,
              std::vector<float>& a, std::vector<float>& o2) {
  o.assign(obs_dim, 0.f);
  a.assign(act_dim, 0.f);
  o2.assign(obs_dim, 0.f);
  for (int i = 0; i < obs_dim; ++i) {
    o[i] = task * 1000.f + serial + 0.001f * i;
    o2[i] = -o[i];
  }
  for (int i = 0; i < act_dim; ++i) a[i] = (float)(task + 0.1 * i);
}

void fill(sac::Replay& rp, int task, int count, int first_serial = 0) {
  std::vector<float> o, a, o2;
  for (int s = first_serial; s < first_serial + count; ++s) {
    make_row(task, s, rp.obs_dim(), rp.act_dim(), o, a, o2);
    rp.add(task, o.data(), a.data(), (float)s, o2.data(), s % 7 == 0);
  }
}

}  // namespace

TEST_CASE("replay: batches are grouped by task and rows stay intact") {
  sac::Replay rp(3, 5, 2, 30, 42);
  CHECK(rp.capacity_per_task() == 10);
  for (int t = 0; t < 3; ++t) fill(rp, t, 6);
  sac::Batch b;
  b.resize(3, 8, 5, 2);
  rp.sample(&b);
  for (int t = 0; t < 3; ++t)
    for (int i = 0; i < 8; ++i) {
      const int r = t * 8 + i;
      const float o0 = b.obs[r * 5];
      CHECK((int)std::floor(o0 / 1000.f) == t);  // the row belongs to its task group
      const int serial = (int)std::lround(o0 - t * 1000.f);
      CHECK(serial >= 0);
      CHECK(serial < 6);
      CHECK(b.reward[r] == (float)serial);
      CHECK(b.next_obs[r * 5 + 3] == -b.obs[r * 5 + 3]);
      CHECK(b.act[r * 2 + 1] == doctest::Approx(t + 0.1));
      CHECK(b.terminal[r] == (serial % 7 == 0 ? 1.f : 0.f));
    }
}

TEST_CASE("replay: ring wrap-around keeps the newest capacity rows") {
  sac::Replay rp(2, 3, 1, 8, 1);  // 4 rows per task
  fill(rp, 0, 10);                // serials 0..9: the ring keeps 6..9
  fill(rp, 1, 2);
  CHECK(rp.size(0) == 4);
  CHECK(rp.size(1) == 2);
  CHECK(rp.total_size() == 6);
  sac::Batch b;
  b.resize(2, 200, 3, 1);
  rp.sample(&b);
  std::vector<int> seen(10, 0);
  for (int i = 0; i < 200; ++i) seen[(int)std::lround(b.obs[i * 3])]++;
  for (int s = 0; s < 6; ++s) CHECK(seen[s] == 0);
  for (int s = 6; s < 10; ++s) CHECK(seen[s] > 0);  // 200 draws over 4 rows: all appear
  for (int i = 200; i < 400; ++i) {
    const int serial = (int)std::lround(b.obs[i * 3] - 1000.f);
    CHECK((serial == 0 || serial == 1));
  }
}

TEST_CASE("replay: same seed gives the same samples, another seed differs") {
  auto draw = [](uint64_t seed) {
    sac::Replay rp(2, 4, 2, 100, seed);
    fill(rp, 0, 40);
    fill(rp, 1, 30);
    sac::Batch b;
    b.resize(2, 16, 4, 2);
    rp.sample(&b);
    rp.sample(&b);
    return b.obs;
  };
  CHECK(draw(5) == draw(5));
  CHECK(draw(5) != draw(6));
}

TEST_CASE("replay: save/load round trip restores contents, cursors and rng") {
  sac::Replay a(3, 4, 2, 30, 9);
  fill(a, 0, 13);  // wrapped
  fill(a, 1, 4);
  fill(a, 2, 10);  // exactly full
  util::ByteWriter saved;
  a.save(saved);
  sac::Replay b(3, 4, 2, 30, 12345);
  util::ByteReader in(saved.bytes().data(), saved.bytes().size(), "replay");
  b.load(in);
  in.expect_done();
  for (int t = 0; t < 3; ++t) CHECK(a.size(t) == b.size(t));
  // the same future: identical samples, and identical overwrites after more adds
  fill(a, 1, 9, 100);
  fill(b, 1, 9, 100);
  sac::Batch ba, bb;
  ba.resize(3, 20, 4, 2);
  bb.resize(3, 20, 4, 2);
  a.sample(&ba);
  b.sample(&bb);
  CHECK(ba.obs == bb.obs);
  CHECK(ba.reward == bb.reward);
  CHECK(ba.terminal == bb.terminal);
  // a truncated section or a shape mismatch is a one-line error
  util::ByteWriter full;
  a.save(full);
  const std::vector<uint8_t>& bytes = full.bytes();
  util::ByteReader cut(bytes.data(), bytes.size() - 10, "replay");
  sac::Replay c(3, 4, 2, 30, 1);
  CHECK_THROWS_AS(c.load(cut), util::Error);
  util::ByteReader again(bytes.data(), bytes.size(), "replay");
  sac::Replay d(3, 5, 2, 30, 1);
  CHECK_THROWS_AS(d.load(again), util::Error);
}

TEST_CASE("replay: sampling an empty task and bad shapes are errors") {
  sac::Replay rp(2, 3, 1, 10, 1);
  fill(rp, 0, 3);
  sac::Batch b;
  b.resize(2, 4, 3, 1);
  CHECK_THROWS_AS(rp.sample(&b), util::Error);
  CHECK_THROWS_AS(sac::Replay(2, 3, 1, 1, 1), util::Error);
}

// ---- finite-difference checks of the losses (double-precision FD over float inputs)
namespace {
const int kT = 3;
const int kOff[kT + 1] = {0, 2, 5, 8};  // uneven groups
const int kN = 8;
}  // namespace

TEST_CASE("losses: critic TD loss gradient matches finite differences, masked rows get 0") {
  std::vector<float> q0(kN), q1(kN), y(kN), mask(kN, 1.f), dq0(kN), dq1(kN), tl(kT);
  for (int r = 0; r < kN; ++r) {
    q0[r] = 0.3f * r - 1.f;
    q1[r] = 0.5f - 0.2f * r;
    y[r] = 0.1f * r * r - 0.7f;
  }
  mask[5] = mask[6] = mask[7] = 0.f;  // task 2 masked
  sac::critic_loss(kT, kOff, q0.data(), q1.data(), y.data(), mask.data(), dq0.data(), dq1.data(),
                   tl.data());
  const float h = 1e-2f;
  for (int r = 0; r < kN; ++r) {
    for (int which = 0; which < 2; ++which) {
      std::vector<float> qp = which ? q1 : q0, qm = qp;
      qp[r] += h;
      qm[r] -= h;
      std::vector<float> g0(kN), g1(kN), t2(kT);
      const double lp = which ? sac::critic_loss(kT, kOff, q0.data(), qp.data(), y.data(),
                                                 mask.data(), g0.data(), g1.data(), t2.data())
                              : sac::critic_loss(kT, kOff, qp.data(), q1.data(), y.data(),
                                                 mask.data(), g0.data(), g1.data(), t2.data());
      const double lm = which ? sac::critic_loss(kT, kOff, q0.data(), qm.data(), y.data(),
                                                 mask.data(), g0.data(), g1.data(), t2.data())
                              : sac::critic_loss(kT, kOff, qm.data(), q1.data(), y.data(),
                                                 mask.data(), g0.data(), g1.data(), t2.data());
      const double fd = (lp - lm) / (2 * h);
      CHECK((which ? dq1[r] : dq0[r]) == doctest::Approx(fd).epsilon(1e-3).scale(1e-3));
    }
  }
  CHECK(dq0[6] == 0.f);
  // per-task statistic: mean of the unmasked term (masked tasks still report their loss)
  double c2 = 0;
  for (int r = 5; r < 8; ++r)
    c2 += (q0[r] - y[r]) * (q0[r] - y[r]) + (q1[r] - y[r]) * (q1[r] - y[r]);
  CHECK(tl[2] == doctest::Approx(c2 / 3).epsilon(1e-5));
  // an infinite target on a masked row never leaks a NaN gradient
  y[6] = INFINITY;
  sac::critic_loss(kT, kOff, q0.data(), q1.data(), y.data(), mask.data(), dq0.data(), dq1.data(),
                   tl.data());
  CHECK(dq0[6] == 0.f);
  CHECK(dq1[6] == 0.f);
}

TEST_CASE("losses: actor loss gradient wrt q0, q1 and log pi matches finite differences") {
  std::vector<float> q0(kN), q1(kN), lp(kN), mask(kN, 1.f), dq0(kN), dq1(kN), dlp(kN), tl(kT);
  const float alpha[kT] = {0.5f, 1.2f, 0.05f};
  for (int r = 0; r < kN; ++r) {
    q0[r] = 0.4f * r - 1.f;
    q1[r] = 1.5f - 0.3f * r;  // far from ties at every row
    lp[r] = -0.6f * r + 0.2f;
  }
  mask[0] = 0.f;
  sac::actor_loss(kT, kOff, q0.data(), q1.data(), lp.data(), alpha, mask.data(), dq0.data(),
                  dq1.data(), dlp.data(), tl.data());
  auto L = [&](const std::vector<float>& a, const std::vector<float>& b,
               const std::vector<float>& c) {
    std::vector<float> g0(kN), g1(kN), g2(kN), t(kT);
    return sac::actor_loss(kT, kOff, a.data(), b.data(), c.data(), alpha, mask.data(), g0.data(),
                           g1.data(), g2.data(), t.data());
  };
  const float h = 1e-2f;
  for (int r = 0; r < kN; ++r) {
    auto fd = [&](int which) {
      std::vector<float> p[3] = {q0, q1, lp}, m[3] = {q0, q1, lp};
      p[which][r] += h;
      m[which][r] -= h;
      return (L(p[0], p[1], p[2]) - L(m[0], m[1], m[2])) / (2 * h);
    };
    CHECK(dq0[r] == doctest::Approx(fd(0)).epsilon(1e-3).scale(1e-3));
    CHECK(dq1[r] == doctest::Approx(fd(1)).epsilon(1e-3).scale(1e-3));
    CHECK(dlp[r] == doctest::Approx(fd(2)).epsilon(1e-3).scale(1e-3));
  }
  CHECK(dq0[0] == 0.f);
  CHECK(dq1[0] == 0.f);
  CHECK(dlp[0] == 0.f);
}

TEST_CASE("losses: alpha loss gradient and TD target") {
  std::vector<float> lp(kN), la = {-0.3f, 0.0f, 0.4f}, g(kT);
  for (int r = 0; r < kN; ++r) lp[r] = -1.f + 0.25f * r;
  sac::alpha_loss(kT, kOff, lp.data(), la.data(), -2.f, g.data());
  const float h = 1e-2f;
  for (int t = 0; t < kT; ++t) {
    std::vector<float> p = la, m = la, gg(kT);
    p[t] += h;
    m[t] -= h;
    const double fd = (sac::alpha_loss(kT, kOff, lp.data(), p.data(), -2.f, gg.data()) -
                       sac::alpha_loss(kT, kOff, lp.data(), m.data(), -2.f, gg.data())) /
                      (2 * h);
    CHECK(g[t] == doctest::Approx(fd).epsilon(1e-3));
  }
  // task 2: entropy -mean log pi = -0.5 is above the target -2 -> alpha must shrink (g > 0);
  // task 0: entropy 0.75 also above; with target +1 it is below -> alpha must grow (g < 0)
  CHECK(g[2] == doctest::Approx(1.5));
  sac::alpha_loss(kT, kOff, lp.data(), la.data(), 1.f, g.data());
  CHECK(g[0] < 0);
  // TD target: terminal rows do not bootstrap, truncated (terminal 0) rows do
  std::vector<float> rew(kN, 1.f), term(kN, 0.f), tq0(kN, 5.f), tq1(kN, 4.f), y(kN);
  const float alpha[kT] = {0.5f, 1.f, 2.f};
  term[1] = 1.f;
  sac::td_target(kT, kOff, rew.data(), term.data(), tq0.data(), tq1.data(), lp.data(), alpha, 0.9f,
                 y.data());
  CHECK(y[1] == 1.f);
  CHECK(y[0] == doctest::Approx(1.f + 0.9f * (4.f - 0.5f * lp[0])));
  CHECK(y[6] == doctest::Approx(1.f + 0.9f * (4.f - 2.f * lp[6])));
}
