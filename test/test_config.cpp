// Tests of src/config: the key table, --set and JSON, profiles, the learning hash.
#include <doctest/doctest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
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
  double dummy = 0;
  for (const char* k : {"sac.actor_lr", "sac.critic_lr", "sac.w_lr", "sac.alpha_lr", "sac.K",
                        "sac.tau", "sac.replay_capacity", "sac.batch_per_task", "sac.gamma"})
    sac.add_float(k, &dummy, util::kAnyLo, util::kAnyHi, "");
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
  app::ConfigTable t;
  app::add_train_fields(t, c);
  app::apply_profile(t, "small");  // (a table without learner keys: the sac.* pairs are skipped)
  CHECK(c.profile == "small");
  CHECK(c.env_steps == 1000000);
  CHECK(c.note.find("not the paper") != std::string::npos);
  app::apply_profile(t, "tiny");
  CHECK(c.env_steps < 10000);
  CHECK(c.episode_length == 50);
  const std::string e = error_of([&] { app::apply_profile(t, "huge"); });
  CHECK(e.find("'profile' = 'huge': expected one of paper|small|reference|tiny") !=
        std::string::npos);
  // every pair of every profile names a key of the trainer (or a learner key, sac.*)
  for (auto& p : app::profiles()) {
    CHECK_FALSE(p.meaning.empty());
    for (auto& kv : p.sets) CHECK((t.find(kv.first) || kv.first.rfind("sac.", 0) == 0));
  }
}

TEST_CASE("config: ranges, open bounds, hidden keys and values set behind the table's back") {
  double x = 1;
  int32_t n = 5;
  std::string s = "a";
  util::ConfigTable t;
  t.add_float("x", &x, 0, INFINITY, "positive", true);
  t.add_int("n", &n, 1, 10, "small");
  t.add_choice("s", &s, {"a", "b"}, "letter");
  t.mark_hidden("s");
  CHECK(util::ConfigTable::range_text(*t.find("x")) == "(0, inf)");
  CHECK(util::ConfigTable::range_text(*t.find("n")) == "[1, 10]");
  CHECK(util::ConfigTable::range_text(*t.find("s")) == "a, b");
  CHECK(std::string(util::ConfigTable::type_name(*t.find("x"))) == "number");
  std::string e = error_of([&] { t.set_text("x", "0", "--set"); });
  CHECK(e == "--set: config key 'x' = '0': expected a number in (0, inf)");
  CHECK_NOTHROW(t.set_text("x", "1e300", "--set"));
  // whole numbers are JSON integers, others doubles
  t.set_text("x", "3000", "--set");
  CHECK(t.to_json()["x"].is_number_integer());
  t.set_text("x", "0.5", "--set");
  CHECK(t.to_json()["x"].is_number_float());
  // hidden keys still work but are never suggested
  CHECK_NOTHROW(t.set_text("s", "b", "--set"));
  CHECK(t.suggest("s2") == " (did you mean: x, n?)");
  // check_values finds what was stored directly
  CHECK_NOTHROW(t.check_values("check"));
  n = 11;
  e = error_of([&] { t.check_values("check"); });
  CHECK(e == "check: config key 'n' = '11': expected an integer in [1, 10]");
  n = 5;
  s = "c";
  CHECK_THROWS_AS(t.check_values("check"), util::Error);
}
