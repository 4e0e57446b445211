// Tests of src/app: configuration, TensorBoard writer/reader, checkpoint container, logs, progress.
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

#include "app/checkpoint.h"
#include "app/config.h"
#include "app/logger.h"
#include "app/progress.h"
#include "app/tensorboard.h"
#include "scratch.h"
#include "util/error.h"

// a fresh scratch folder, removed at exit
static std::string scratch(const std::string& name) {
  return test_util::scratch_dir("paco_test_app", name);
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

// ---- TensorBoard ----

TEST_CASE("crc32c: known vectors, fast path equals the reference") {
  // the RFC 3720 check value of "123456789"
  CHECK(app::crc32c("123456789", 9) == 0xE3069283u);
  CHECK(app::crc32c_reference("123456789", 9) == 0xE3069283u);
  std::string s;
  for (int i = 0; i < 1000; ++i) s.push_back((char)(i * 37 + 11));
  for (size_t n : {0, 1, 7, 8, 9, 63, 1000})
    CHECK(app::crc32c(s.data(), n) == app::crc32c_reference(s.data(), n));
  // chaining two halves equals one call
  CHECK(app::crc32c(s.data() + 500, 500, app::crc32c(s.data(), 500)) ==
        app::crc32c(s.data(), 1000));
}

TEST_CASE("tensorboard: written file reads back with CRCs and tags; corruption is caught") {
  std::string d = scratch("tb");
  std::string path = d + "/events.out.tfevents.1.test";
  {
    app::TensorBoardWriter w;
    w.open(path);
    w.scalar("train/alpha/reach", 10, 0.5f, 123.0);
    w.scalar("eval/success_mean", 20, 0.25f, 124.0);
  }
  auto ev = app::read_tensorboard(path);
  REQUIRE(ev.size() == 3);
  CHECK(ev[0].file_version == "brain.Event:2");
  CHECK(ev[1].step == 10);
  REQUIRE(ev[1].tags.size() == 1);
  CHECK(ev[1].tags[0] == "train/alpha/reach");
  CHECK(ev[1].values[0] == 0.5f);
  CHECK(ev[1].wall_time == 123.0);
  CHECK(ev[2].tags[0] == "eval/success_mean");
  CHECK(ev[2].values[0] == 0.25f);
  // reopening appends without a second file_version record
  {
    app::TensorBoardWriter w;
    w.open(path);
    w.scalar("x", 30, 1.0f, 125.0);
  }
  ev = app::read_tensorboard(path);
  REQUIRE(ev.size() == 4);
  CHECK(ev[3].file_version.empty());

  // flip one data byte: the data CRC fails
  uint64_t size = app::file_size(path);
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(size - 8);
    char c;
    f.read(&c, 1);
    f.seekp(size - 8);
    c ^= 1;
    f.write(&c, 1);
  }
  std::string e = error_of([&] { app::read_tensorboard(path); });
  CHECK(e.find("bad data CRC") != std::string::npos);
  app::truncate_file(path, size - 3);
  e = error_of([&] { app::read_tensorboard(path); });
  CHECK(e.find("truncated") != std::string::npos);
}

// ---- checkpoint ----

static void write_sample_ckpt(const std::string& path) {
  app::CheckpointWriter w;
  w.header.env_steps = 1500;
  w.header.updates = 150;
  w.header.config_hash = 0xABCDEFull;
  auto& s = w.section("params");
  std::vector<float> p(1000);
  for (int i = 0; i < 1000; ++i) p[i] = 0.001f * i;
  s.put_vector(p);
  s.put<int32_t>(-7);
  auto& r = w.section("rng");
  r.put<uint64_t>(99);
  w.write(path);
}

TEST_CASE("checkpoint: round trip of sections and header") {
  std::string d = scratch("ckpt");
  std::string path = d + "/" + app::checkpoint_name(1500);
  write_sample_ckpt(path);
  CHECK(!app::file_exists(path + ".tmp"));
  app::CheckpointReader r(path);
  CHECK(r.header.env_steps == 1500);
  CHECK(r.header.updates == 150);
  CHECK(r.header.config_hash == 0xABCDEFull);
  CHECK(r.has("params"));
  CHECK(!r.has("replay"));
  auto s = r.section("params");
  std::vector<float> p;
  s.get_vector(p);
  REQUIRE(p.size() == 1000);
  CHECK(p[999] == 0.001f * 999);
  CHECK(s.get<int32_t>() == -7);
  s.expect_done();
  CHECK(r.section("rng").get<uint64_t>() == 99);
  CHECK_THROWS_AS(r.section("replay"), util::Error);
  // reading past a section's end is an error, not garbage
  auto s2 = r.section("rng");
  s2.get<uint64_t>();
  CHECK_THROWS_AS(s2.get<uint64_t>(), util::Error);
}

TEST_CASE("checkpoint: corrupted and truncated files are refused with one line naming the file") {
  std::string d = scratch("ckpt_bad");
  std::string good = d + "/" + app::checkpoint_name(1000);
  std::string bad = d + "/" + app::checkpoint_name(2000);
  write_sample_ckpt(good);
  write_sample_ckpt(bad);
  uint64_t size = app::file_size(bad);
  // one flipped bit in the middle
  {
    std::fstream f(bad, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(size / 2);
    char c;
    f.read(&c, 1);
    f.seekp(size / 2);
    c ^= 0x10;
    f.write(&c, 1);
  }
  std::string e = error_of([&] { app::CheckpointReader r(bad); });
  CHECK(e.find(bad) != std::string::npos);
  CHECK(e.find("corrupted") != std::string::npos);
  CHECK(e.find('\n') == std::string::npos);
  // truncated
  write_sample_ckpt(bad);
  app::truncate_file(bad, size - 100);
  e = error_of([&] { app::CheckpointReader r(bad); });
  CHECK(e.find(bad) != std::string::npos);
  CHECK(e.find("truncated") != std::string::npos);
  app::truncate_file(bad, 10);
  e = error_of([&] { app::CheckpointReader r(bad); });
  CHECK(e.find("truncated") != std::string::npos);
  // not a checkpoint at all
  {
    std::ofstream f(bad);
    f << std::string(200, 'x');
  }
  e = error_of([&] { app::CheckpointReader r(bad); });
  CHECK(e.find("bad magic") != std::string::npos);
  // the good one is still readable
  app::CheckpointReader ok(good);
  CHECK(ok.header.env_steps == 1500);
}

TEST_CASE("checkpoint folder: latest pointer, listing and pruning") {
  std::string d = scratch("ckpt_dir");
  CHECK(app::read_latest(d).empty());
  for (uint64_t s : {500, 1000, 1500, 2000}) {
    write_sample_ckpt(d + "/" + app::checkpoint_name(s));
    app::write_latest(d, app::checkpoint_name(s));
  }
  CHECK(app::read_latest(d) == d + "/" + app::checkpoint_name(2000));
  CHECK(app::list_checkpoints(d).size() == 4);
  app::prune_checkpoints(d, 2);
  auto left = app::list_checkpoints(d);
  REQUIRE(left.size() == 2);
  CHECK(left[0] == d + "/" + app::checkpoint_name(1500));
  CHECK(left[1] == d + "/" + app::checkpoint_name(2000));
}

// ---- logs ----

TEST_CASE("logs: truncation back to a checkpoint's positions drops later rows exactly") {
  std::string d = scratch("logs");
  app::LogPositions none, at;
  {
    app::RunLogs logs;
    logs.open(d, {"env_steps", "loss"}, {"env_steps", "success"}, true, false, none);
    logs.train_row({100, 0.5});
    logs.eval_row({100, 0.1});
    logs.eval_json({{"env_steps", 100}});
    logs.scalar("loss", 100, 0.5f);
    at = logs.positions();
    logs.train_row({200, 0.25});
    logs.eval_row({200, 0.2});
    logs.eval_json({{"env_steps", 200}});
    logs.scalar("loss", 200, 0.25f);
    logs.close();
  }
  {
    app::RunLogs logs;
    logs.open(d, {"env_steps", "loss"}, {"env_steps", "success"}, true, true, at);
    logs.train_row({200, 0.125});
    logs.close();
  }
  std::ifstream in(d + "/train.csv");
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(all == "env_steps,loss\n100,0.5\n200,0.125\n");
  std::ifstream ej(d + "/eval.jsonl");
  std::string js((std::istreambuf_iterator<char>(ej)), std::istreambuf_iterator<char>());
  CHECK(js == "{\"env_steps\":100}\n");
  auto ev = app::read_tensorboard(d + "/tb/" + at.tb_name);
  REQUIRE(ev.size() == 2);
  CHECK(ev[1].step == 100);
  // a header from another build is refused
  app::CsvFile f;
  CHECK_THROWS_AS(f.open(d + "/train.csv", {"env_steps", "other"}, true), util::Error);
}

TEST_CASE("progress: status text") {
  app::ProgressState s;
  s.env_steps = 1200000;
  s.total = 20000000;
  s.env_steps_per_s = 300;
  s.updates_per_s = 30;
  s.mean_success = 0.305;
  std::string t = app::Progress::format(s);
  CHECK(t.find("1.20M/20.00M env steps") != std::string::npos);
  CHECK(t.find("300 env-steps/s") != std::string::npos);
  CHECK(t.find("30.0 updates/s") != std::string::npos);
  CHECK(t.find("ETA 17h24m") != std::string::npos);
  CHECK(t.find("success 30.5%") != std::string::npos);
}

#include "app/backend.h"
#include "app/eval.h"
#include "app/trainer.h"

TEST_CASE("eval: deterministic, separate stream, leaves the learner's state untouched") {
  auto s = app::make_setup("toy", "paco", "tiny");
  s->train.eval_episodes = 3;
  auto learner = s->backend->make_learner(s->train);
  // give the learner some data and updates so its policy is not trivial
  auto envs = s->backend->make_envs(s->train, "train", 0, app::Backend::Copies{});
  std::vector<float> act(envs->size() * envs->act_dim()), obs(envs->size() * envs->obs_dim());
  app::UpdateStats st;
  for (int k = 0; k < 100; ++k) {
    learner->act(envs->obs(), envs->task(), envs->size(), false, act.data());
    std::copy(envs->obs(), envs->obs() + obs.size(), obs.begin());
    envs->step(act.data());
    learner->store(obs.data(), act.data(), envs->reward(), envs->next_obs(), envs->terminated(),
                   envs->task(), envs->size());
    learner->update(st);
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

TEST_CASE("median: odd and even counts, unsorted input, none") {
  CHECK(app::median({0.03, 0.01, 0.02}) == 0.02);
  CHECK(app::median({0.04, 0.01, 0.03, 0.02}) == doctest::Approx(0.025).epsilon(1e-15));
  CHECK(app::median({5.0}) == 5.0);
  CHECK(app::median({}) == 0.0);
}
