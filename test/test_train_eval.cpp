// Tests of src/train's evaluation: determinism, its own stream, success counts.
#include <doctest/doctest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "scratch.h"
#include "train/backend.h"
#include "train/eval.h"
#include "train/trainer.h"
#include "util/error.h"

TEST_CASE("eval: deterministic, separate stream, leaves the learner's state untouched") {
  auto s = app::make_setup("toy", "paco", "tiny");
  s->train.eval_episodes = 3;
  auto learner = s->backend->make_learner(s->train);
  // give the learner some data and updates so its policy is not trivial
  auto envs = s->backend->make_envs(s->train, "train", 0, app::Backend::Copies{});
  std::vector<float> act(envs->size() * envs->act_dim()), obs(envs->size() * envs->obs_dim());
  for (int k = 0; k < 100; ++k) {
    learner->act(envs->obs(), envs->task(), envs->size(), false, act.data());
    std::copy(envs->obs(), envs->obs() + obs.size(), obs.begin());
    envs->step(act.data());
    learner->store(obs.data(), act.data(), envs->reward(), envs->next_obs(), envs->terminated(),
                   envs->task(), envs->size());
    learner->update();
  }
  auto before = learner->state_bytes();
  app::EvalResult a = app::evaluate(*s->backend, *learner, s->train, 0);
  app::EvalResult b = app::evaluate(*s->backend, *learner, s->train, 0);
  app::EvalResult c = app::evaluate(*s->backend, *learner, s->train, 1);
  CHECK(learner->state_bytes() == before);  // no noise drawn, nothing learned
  CHECK(a.ret == b.ret);
  CHECK(a.success == b.success);
  CHECK(a.ret != c.ret);  // another evaluation number: other starts/goals
  CHECK(a.episodes_per_task == 3);
  REQUIRE(a.success.size() == 10);
  for (double v : a.success) CHECK((v >= 0 && v <= 1));
  // any-step success: episode returns are sums of 50 per-step rewards (tiny: 50-step episodes)
  for (double r : a.ret) CHECK(r <= 50.0);
  // the episodes in waves of 1 or 2 per task (less memory): the same episodes, the same sums
  for (int wave : {1, 2}) {
    app::EvalResult w = app::evaluate(*s->backend, *learner, s->train, 0, wave);
    CHECK(w.ret == a.ret);
    CHECK(w.success == a.success);
  }
}

TEST_CASE("eval: success rates are counts over episodes, the mean over all episodes") {
  // 3 tasks × 10 episodes: 10, 3 and 0 successes; returns 1, 2, 3 per episode
  const int T = 3, copies = 10;
  std::vector<uint8_t> ok((size_t)T * copies, 0);
  std::vector<double> ret((size_t)T * copies);
  for (int k = 0; k < copies; ++k) {
    ok[k] = 1;
    ok[copies + k] = k < 3;
    for (int t = 0; t < T; ++t) ret[(size_t)t * copies + k] = t + 1;
  }
  const app::EvalResult r = app::eval_aggregate(T, copies, ok.data(), ret.data());
  CHECK(r.episodes_per_task == 10);
  // exact: ten summed tenths would give 0.9999999999999999
  CHECK(r.success[0] == 1.0);
  CHECK(r.success[1] == 3 / 10.0);
  CHECK(r.success[2] == 0.0);
  CHECK(r.success_mean == 13 / 30.0);
  CHECK(r.ret[1] == doctest::Approx(2.0));
  CHECK(r.return_mean == doctest::Approx(2.0));
}
