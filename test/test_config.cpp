// Tests of src/config: the key table, --set and JSON, profiles, the learning hash.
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

#include "config/config.h"
#include "scratch.h"
#include "util/error.h"

// a fresh scratch folder, removed at exit
static std::string scratch(const std::string& name) {
  return test_util::scratch_dir("paco_test_config", name);
}

static std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const util::Error& e) {
    return e.what();
  }
  return "";
}

// ---- config ----

TEST_CASE("config: defaults are the paper's trainer settings") {
  app::TrainConfig c;
  CHECK(c.env_steps == 20000000);
  CHECK(c.warmup_vec_steps == 1500);
  CHECK(c.eval_every == 200000);
  CHECK(c.eval_episodes == 10);
  CHECK(c.episode_length == 150);
  CHECK(c.variation == "rand");
  CHECK(c.preset == "paco");
}

TEST_CASE("config: --set, JSON and their one-line errors") {
  app::TrainConfig c;
  app::ConfigTable t;
  app::add_train_fields(t, c);
  t.apply_assignment("env_steps=1e6");
  CHECK(c.env_steps == 1000000);
  t.apply_assignment("variation=fixed");
  CHECK(c.variation == "fixed");
  t.apply_assignment("tensorboard=false");
  CHECK(!c.tensorboard);

  std::string e = error_of([&] { t.apply_assignment("env_stepz=5"); });
  CHECK(e.find("unknown config key 'env_stepz'") != std::string::npos);
  CHECK(e.find("env_steps") != std::string::npos);  // suggestion
  CHECK(e.find('\n') == std::string::npos);
  // suggestions: near keys only, the closest first, at most five
  CHECK(t.suggest("env_stepz").find(" (did you mean: env_steps") == 0);
  CHECK(t.suggest("zzzzzzzz").empty());
  app::ConfigTable sac;
  for (const char* k : {"sac.actor_lr", "sac.critic_lr", "sac.w_lr", "sac.alpha_lr", "sac.K",
                        "sac.tau", "sac.replay_capacity", "sac.batch_per_task", "sac.gamma"})
    sac.add_external(k, [](const std::string&) {}, [] { return std::string("0"); }, "");
  CHECK(sac.suggest("sac.lr").find("sac.actor_lr") != std::string::npos);
  CHECK(sac.suggest("sac.lr").find("sac.critic_lr") != std::string::npos);
  CHECK(sac.suggest("sac.lr").find("sac.replay_capacity") == std::string::npos);
  CHECK(sac.suggest("sac.batch_size").find("sac.batch_per_task") != std::string::npos);
  const std::string lr = sac.suggest("sac.lr");
  CHECK(std::count(lr.begin(), lr.end(), ',') <= 4);
  e = error_of([&] { t.apply_assignment("eval_episodes=0"); });
  CHECK(e.find("'eval_episodes'") != std::string::npos);
  CHECK(e.find("[1, 1e+06]") != std::string::npos);
  e = error_of([&] { t.apply_assignment("eval_episodes=2.5"); });
  CHECK(e.find("expected an integer") != std::string::npos);
  e = error_of([&] { t.apply_assignment("threads=abc"); });
  CHECK(e.find("'threads'") != std::string::npos);
  e = error_of([&] { t.apply_assignment("variation=sometimes"); });
  CHECK(e.find("rand|fixed") != std::string::npos);
  e = error_of([&] { t.apply_assignment("noequals"); });
  CHECK(e.find("key=value") != std::string::npos);
  CHECK(e.find('\n') == std::string::npos);

  nlohmann::json j = {{"seed", 7}, {"eval_every", 5000}};
  t.apply_json(j, "test.json");
  CHECK(c.seed == 7);
  CHECK(c.eval_every == 5000);
  e = error_of([&] { t.apply_json({{"seed", "seven"}}, "test.json"); });
  CHECK(e.find("test.json: config key 'seed'") != std::string::npos);
  e = error_of([&] { t.apply_json({{"bogus", 1}}, "test.json"); });
  CHECK(e.find("unknown config key 'bogus'") != std::string::npos);
}

TEST_CASE("config: JSON round trip and learning hash") {
  app::TrainConfig a, b;
  app::ConfigTable ta, tb;
  app::add_train_fields(ta, a);
  app::add_train_fields(tb, b);
  ta.apply_assignment("seed=42");
  ta.apply_assignment("warmup_policy=uniform");
  tb.apply_json(ta.to_json(), "roundtrip");
  CHECK(b.seed == 42);
  CHECK(b.warmup_policy == "uniform");
  CHECK(ta.learning_hash() == tb.learning_hash());
  // run-control keys do not change the hash; learning keys do
  tb.apply_assignment("env_steps=5");
  CHECK(ta.learning_hash() == tb.learning_hash());
  tb.apply_assignment("seed=43");
  CHECK(ta.learning_hash() != tb.learning_hash());
}

TEST_CASE("config: profiles") {
  app::TrainConfig c;
  app::apply_profile_to_train("small", c);
  CHECK(c.env_steps == 1000000);
  CHECK(c.note.find("not the paper") != std::string::npos);
  app::apply_profile_to_train("tiny", c);
  CHECK(c.env_steps < 10000);
  CHECK_THROWS_AS(app::apply_profile_to_train("huge", c), util::Error);
}
