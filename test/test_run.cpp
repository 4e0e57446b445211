// Tests of src/run: TensorBoard writer/reader, checkpoint container and folder, logs, progress.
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

#include "run/checkpoint.h"
#include "run/logger.h"
#include "run/progress.h"
#include "run/tensorboard.h"
#include "scratch.h"
#include "util/error.h"
#include "util/fs.h"

// a fresh scratch folder, removed at exit
static std::string scratch(const std::string& name) {
  return test_util::scratch_dir("paco_test_run", name);
}

static std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const util::Error& e) {
    return e.what();
  }
  return "";
}

// ---- TensorBoard ----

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
  CHECK(!util::file_exists(path + ".tmp"));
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
  // another format version: refused in one line that names the file and both versions
  {
    app::CheckpointWriter w;
    w.header.version = app::kCheckpointVersion - 1;
    w.section("rng").put<uint64_t>(99);
    w.write(bad);
  }
  CHECK(app::checkpoint_version(bad) == app::kCheckpointVersion - 1);
  e = error_of([&] { app::CheckpointReader r(bad); });
  CHECK(e == util::fmt("checkpoint %s was written by format version %u; this build reads %u",
                       bad.c_str(), app::kCheckpointVersion - 1, app::kCheckpointVersion));
  // the good one is still readable
  CHECK(app::checkpoint_version(good) == app::kCheckpointVersion);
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
