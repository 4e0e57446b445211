// The `benchmark` key on the trainer's side: its checks, the MT50 presets (K = 20, a replay of 1e5
// per task), the learner's shape and memory plan at T tasks, tiny runs on MT10 (bit-identical to
// before the key, and to `--benchmark mt10`), MT1, a 3-task list and MT50 (train, eval, analyse,
// export), and checkpoints that record their benchmark and refuse another.
#include <doctest/doctest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "child_process.h"
#include "nn/tile_gemm.h"
#include "paco/agent.h"
#include "paco/config.h"
#include "run/checkpoint.h"
#include "scratch.h"
#include "train/benchmark_key.h"
#include "train/from_checkpoint.h"
#include "train/trainer.h"
#include "util/error.h"
#include "util/fs.h"
#include "util/memory.h"

namespace {

using test_util::slurp;

std::string scratch(const std::string& name) {
  return test_util::scratch_dir("paco_test_train_benchmark", name);
}

// run the program to its end; its exit code (stdout, stderr appended to dir/out.txt, dir/err.txt)
int run_main(const std::vector<std::string>& args, const std::string& dir) {
  pid_t pid = test_util::spawn_main(args, dir + "/out.txt", dir + "/err.txt", true);
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// the message of the util::Error that f throws ("" if none)
template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const util::Error& e) {
    return e.what();
  }
  return "";
}

// FNV-1a 64 of a file's bytes
uint64_t fnv1a(const std::string& bytes) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

// the header cells of a CSV file
std::vector<std::string> csv_header(const std::string& path) {
  std::istringstream in(slurp(path));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> cells;
  std::stringstream ls(line);
  for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
  return cells;
}

// the last line of a JSON-lines file, parsed
nlohmann::json last_json_line(const std::string& path) {
  std::istringstream in(slurp(path));
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return nlohmann::json::parse(last);
}

// the tiny profile's short run, one thread
std::vector<std::string> tiny_run(const std::string& run_dir, std::vector<std::string> more) {
  std::vector<std::string> a = {"train", "--profile", "tiny", "--threads",
                                "1",     "--run-dir", run_dir};
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

}  // namespace

TEST_CASE("benchmark key: mt10 by default, canonical spelling, one-line errors naming the key") {
  auto s = app::make_setup("mt10", "paco", "paper");
  CHECK(s->train.benchmark == "mt10");
  CHECK(s->backend->task_names().size() == 10);
  CHECK(s->backend->task_names()[0] == "reach");
  // canonical spellings
  CHECK(app::make_setup("mt10", "paco", "tiny", " MT50 ")->train.benchmark == "mt50");
  auto list = app::make_setup("mt10", "paco", "tiny", "reach, push ,peg-insert-side-v2");
  CHECK(list->train.benchmark == "reach,push,peg-insert-side");
  CHECK(list->backend->task_names() ==
        std::vector<std::string>({"reach", "push", "peg-insert-side"}));
  list->backend->validate();
  // bad texts: one line naming the key, with the parser's suggestion
  for (const char* bad : {"mt5", "reach,reach", "mt1:rech", "", "push,drawer-opn"}) {
    INFO(bad);
    const std::string e = error_of([&] { app::make_setup("mt10", "paco", "paper", bad); });
    CHECK(e.find("config key 'benchmark'") != std::string::npos);
    CHECK(e.find('\n') == std::string::npos);
  }
  CHECK(error_of([] {
          app::make_setup("mt10", "paco", "paper", "mt5");
        }).find("did you mean: mt50") != std::string::npos);
  CHECK(error_of([] {
          app::make_setup("mt10", "paco", "paper", "push,drawer-opn");
        }).find("drawer-open") != std::string::npos);
  CHECK(error_of([] {
          app::make_setup("mt10", "paco", "paper", "reach,reach");
        }).find("listed twice") != std::string::npos);
  // set after the preset and profile were resolved for MT10's ten tasks: refused, not half-applied
  s->table.set_text("benchmark", "mt50", "test");
  const std::string late = error_of([&] { s->backend->validate(); });
  CHECK(late.find("set after the preset") != std::string::npos);
  // the toy test backend keeps its own tasks
  auto toy = app::make_setup("toy", "paco", "tiny");
  toy->backend->validate();
  toy->table.set_text("benchmark", "mt50", "test");
  CHECK(error_of([&] { toy->backend->validate(); }).find("toy backend") != std::string::npos);
  // the learning hash: mt10 is what runs from before the key had; another benchmark differs
  auto a = app::make_setup("mt10", "paco", "paper"),
       b = app::make_setup("mt10", "paco", "paper", "mt1:reach");
  b->table.set_text("sac.replay_capacity", "1000000", "test");  // only the benchmark differs
  b->table.set_text("env_steps", "20000000", "test");
  CHECK(a->table.learning_hash() != b->table.learning_hash());
}

TEST_CASE("benchmark presets: the paper's MT50 setting (K = 20, batch 6400, replay 1e5 per task)") {
  auto v = [](const std::unique_ptr<app::Setup>& s, const char* k) {
    return s->table.value_text(k);
  };
  // PaCo at MT50: K = 20, 128 rows per task (6400 in all), 5e6 transitions, 100M env steps
  auto paco50 = app::make_setup("mt10", "paco", "paper", "mt50");
  CHECK(v(paco50, "sac.K") == "20");
  CHECK(v(paco50, "sac.batch_per_task") == "128");
  CHECK(v(paco50, "sac.replay_capacity") == "5000000");
  CHECK(v(paco50, "env_steps") == "100000000");
  CHECK(v(paco50, "eval_every") == "1000000");
  CHECK(v(paco50, "sac.hidden") == "400");
  paco50->backend->validate();
  auto learner_cfg = [](const std::unique_ptr<app::Setup>& s) {
    auto l = s->backend->make_learner(s->train);
    return l->paco_agent()->config();
  };
  // the learner's shape follows (tiny nets: the batch is batch_per_task x T)
  auto tiny50 = app::make_setup("mt10", "paco", "tiny", "mt50");
  {
    auto l = tiny50->backend->make_learner(tiny50->train);
    CHECK(l->num_tasks() == 50);
    CHECK(l->paco_agent()->config().num_tasks == 50);
    CHECK(l->paco_agent()->batch_rows() == 8 * 50);
    int K = 0;
    CHECK(l->task_vectors(&K).size() == (size_t)50 * 20);
    CHECK(K == 20);
  }
  // MT-SAC (one-hot of width 50) and MH-SAC (50 heads) at MT50
  auto mt = app::make_setup("mt10", "mt-sac", "tiny", "mt50");
  CHECK(v(mt, "sac.K") == "1");
  CHECK(learner_cfg(mt).append_task_id);
  CHECK(learner_cfg(mt).num_tasks == 50);
  auto mh = app::make_setup("mt10", "mh-sac", "paper", "mt50");
  CHECK(v(mh, "sac.K") == "50");
  CHECK(v(mh, "sac.replay_capacity") == "5000000");
  mh->backend->validate();
  CHECK(v(app::make_setup("mt10", "single-task-sac", "paper", "mt50"), "sac.K") == "50");
  CHECK(v(app::make_setup("mt10", "paco-k8", "paper", "mt50"), "sac.K") == "8");
  // K = T = 10 with one-hot w is an MT10 preset: one line elsewhere
  auto onehot = app::make_setup("mt10", "paco-k10-onehot", "paper", "mt50");
  CHECK(error_of([&] { onehot->backend->validate(); }).find("K = num_tasks") != std::string::npos);
  // MT10 unchanged; MT1 and a 3-task list: 1e5 per task, 2M env steps per task, K = 5
  auto paco10 = app::make_setup("mt10", "paco", "paper");
  CHECK(v(paco10, "sac.K") == "5");
  CHECK(v(paco10, "sac.replay_capacity") == "1000000");
  CHECK(v(paco10, "env_steps") == "20000000");
  auto one = app::make_setup("mt10", "paco", "paper", "mt1:reach");
  CHECK(v(one, "sac.K") == "5");
  CHECK(v(one, "sac.replay_capacity") == "100000");
  CHECK(v(one, "env_steps") == "2000000");
  auto three = app::make_setup("mt10", "paco", "small", "reach,push,peg-insert-side");
  CHECK(v(three, "sac.replay_capacity") == "300000");
  CHECK(v(three, "env_steps") == "300000");
  CHECK(v(three, "sac.batch_per_task") == "32");
}

TEST_CASE("benchmark memory plan: counts T = 50 and refuses at start what cannot fit") {
  auto s10 = app::make_setup("mt10", "paco", "tiny");
  auto s50 = app::make_setup("mt10", "paco", "tiny", "mt50");
  auto plan = [](const std::unique_ptr<app::Setup>& s) {
    paco::Config c;
    c.num_tasks = app::benchmark_of(s->train).size();
    paco::apply_preset(s->train.preset, &c);
    c.hidden = 32;
    c.hidden_layers = 2;
    c.batch_per_task = 8;
    // the agent's plan plus the replay ring (2 x 39 + 4 + 2 floats per row)
    return paco::Agent::planned_bytes(c) +
           (size_t)std::stoll(s->table.value_text("sac.replay_capacity")) * 84 * 4;
  };
  const size_t b10 = plan(s10), b50 = plan(s50);
  CHECK(b50 > 3 * b10);  // T = 50: w, alpha, composed weights and batch per task, 5x the replay
  // a budget between the two: MT10's learner fits, MT50's is refused in one line
  util::set_memory_budget(util::memory_charged() + (b10 + b50) / 2);
  std::string e;
  try {
    CHECK_NOTHROW(s10->backend->make_learner(s10->train));
    e = error_of([&] { s50->backend->make_learner(s50->train); });
  } catch (...) {
    util::set_memory_budget(0);
    throw;
  }
  util::set_memory_budget(0);
  CHECK(e.find("not enough memory") != std::string::npos);
  CHECK(e.find('\n') == std::string::npos);
}

TEST_CASE("benchmark runs: MT10 as before; mt1, a 3-task list and mt50 end to end; records") {
  const std::string d = scratch("runs");
  // MT10, tiny: the default and --benchmark mt10 give the same bytes
  const std::vector<std::string> mt10 = {"--env-steps", "600",    "--eval-every",
                                         "300",         "--seed", "3"};
  auto with = [](std::vector<std::string> a, const std::vector<std::string>& more) {
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  REQUIRE(run_main(tiny_run(d + "/def", with(mt10, {"--dump-params", d + "/def.bin"})), d) == 0);
  REQUIRE(run_main(tiny_run(d + "/flag",
                            with(mt10, {"--benchmark", "mt10", "--dump-params", d + "/flag.bin"})),
                   d) == 0);
  const std::string params = slurp(d + "/def.bin"), eval_csv = slurp(d + "/def/eval.csv");
  REQUIRE(params.size() > 10000);
  CHECK(params == slurp(d + "/flag.bin"));
  CHECK(eval_csv == slurp(d + "/flag/eval.csv"));
  // eval.jsonl equal but for its wall-clock "seconds"
  auto without_seconds = [](nlohmann::json j) {
    j.erase("seconds");
    return j;
  };
  CHECK(without_seconds(last_json_line(d + "/def/eval.jsonl")) ==
        without_seconds(last_json_line(d + "/flag/eval.jsonl")));
  CHECK(csv_header(d + "/def/eval.csv").size() == 5 + 2 * 10);
  // ... and the bytes the program wrote before the key existed (main at 5beb522, the same
  // command): recorded for the avx512 kernels (they depend on the ISA, as test_paco's hashes)
  const std::map<std::string, std::pair<uint64_t, uint64_t>> before = {
      {"avx512", {0xbdfbec96e7c00fecull, 0xa5f3cdd80e763a80ull}},
  };
  const auto it = before.find(nn::tile_gemm_isa());
  const std::string got =
      util::fmt("params 0x%016llxull, eval.csv 0x%016llxull", (unsigned long long)fnv1a(params),
                (unsigned long long)fnv1a(eval_csv));
  if (it != before.end()) {
    CHECK_MESSAGE(fnv1a(params) == it->second.first, got);
    CHECK_MESSAGE(fnv1a(eval_csv) == it->second.second, got);
  } else {
    MESSAGE("no recorded MT10 bytes for the " << nn::tile_gemm_isa() << " kernels: " << got);
  }
  // its checkpoint records the benchmark
  {
    app::CheckpointReader r(app::read_latest(d + "/def/ckpt"));
    REQUIRE(r.has("benchmark"));
    CHECK(app::checkpoint_benchmark(r, app::checkpoint_config(r)).text() == "mt10");
  }

  // MT1: one task, sizes per task (200 env steps, a replay of 2000)
  REQUIRE(run_main(tiny_run(d + "/one", {"--benchmark", "mt1:reach"}), d) == 0);
  {
    const auto cfg = nlohmann::json::parse(slurp(d + "/one/config.json"));
    CHECK(cfg["benchmark"] == "mt1:reach");
    CHECK(cfg["env_steps"] == 200);
    CHECK(cfg["sac.replay_capacity"] == 2000);
    const auto eval = csv_header(d + "/one/eval.csv");
    CHECK(eval.size() == 5 + 2);
    CHECK(std::count(eval.begin(), eval.end(), "success_reach") == 1);
    CHECK(csv_header(d + "/one/train.csv").size() == 15 + 4);
    app::CheckpointReader r(app::read_latest(d + "/one/ckpt"));
    const env::Benchmark b = app::checkpoint_benchmark(r, app::checkpoint_config(r));
    CHECK(b.text() == "mt1:reach");
    CHECK(b.tasks() == std::vector<std::string>({"reach"}));
  }

  // the paper's 3-task study's tasks, in the given order
  REQUIRE(run_main(tiny_run(d + "/three", {"--benchmark", "reach,push,peg-insert-side",
                                           "--env-steps", "300", "--eval-every", "0"}),
                   d) == 0);
  {
    const auto eval = csv_header(d + "/three/eval.csv");
    REQUIRE(eval.size() == 5 + 2 * 3);
    CHECK(eval[5] == "success_reach");
    CHECK(eval[6] == "success_push");
    CHECK(eval[7] == "success_peg-insert-side");
    const auto train = csv_header(d + "/three/train.csv");
    REQUIRE(train.size() == 15 + 4 * 3);
    CHECK(train.back() == "loss_peg-insert-side");
    const auto rec = last_json_line(d + "/three/eval.jsonl");
    CHECK(rec["tasks"].size() == 3);
    CHECK(rec["task_vectors"]["w"].size() == 3);
    CHECK(rec["task_vectors"]["tasks"][2] == "peg-insert-side");
  }

  // MT50: a short tiny run, then eval, analyse and export on its checkpoint
  const std::string m = d + "/mt50";
  REQUIRE_MESSAGE(run_main(tiny_run(m, {"--benchmark", "mt50", "--env-steps", "1500",
                                        "--warmup-vec-steps", "10", "--eval-every", "0"}),
                           d) == 0,
                  slurp(d + "/err.txt"));
  {
    const auto cfg = nlohmann::json::parse(slurp(m + "/config.json"));
    CHECK(cfg["benchmark"] == "mt50");
    CHECK(cfg["sac.K"] == 20);
    CHECK(cfg["sac.replay_capacity"] == 100000);
    CHECK(csv_header(m + "/eval.csv").size() == 5 + 2 * 50);
    const auto train = csv_header(m + "/train.csv");
    REQUIRE(train.size() == 15 + 4 * 50);
    CHECK(train[15] == "success_assembly");
    CHECK(train[15 + 49] == "success_window-close");
  }
  REQUIRE(run_main({"eval", "--run", m, "--episodes", "1", "--threads", "1", "--benchmark", "mt50"},
                   d) == 0);
  {
    const auto j = nlohmann::json::parse(slurp(m + "/eval_final.json"));
    CHECK(j["benchmark"] == "mt50");
    CHECK(j["tasks"].size() == 50);
    CHECK(j["task_vectors"]["K"] == 20);
  }
  REQUIRE(run_main({"analyse", "--ckpt", app::read_latest(m + "/ckpt"), "--out", m + "/an"}, d) ==
          0);
  const std::string w_csv = slurp(m + "/an/w.csv");
  CHECK(std::count(w_csv.begin(), w_csv.end(), '\n') >= 50);
  REQUIRE(run_main({"export", "--run", m, "--out", m + "/actor.safetensors"}, d) == 0);
  CHECK(slurp(m + "/actor.safetensors").find("\"benchmark\\\":\\\"mt50\\\"") != std::string::npos);

  // another benchmark than the checkpoint's: one line for every command that loads it
  struct Refusal {
    std::vector<std::string> args;
    std::string expect;
  };
  const std::string one_ckpt = app::read_latest(d + "/one/ckpt");
  const std::vector<Refusal> refusals = {
      {{"eval", "--run", d + "/one", "--benchmark", "mt10"},
       "checkpoint was trained on mt1:reach (1 task), this run asks for mt10 (10 tasks)"},
      {{"train", "--resume", d + "/one", "--benchmark", "mt50"},
       "was trained on mt1:reach (1 task), this run asks for mt50 (50 tasks)"},
      {{"train", "--resume", d + "/one", "--set", "benchmark=reach"},
       "was trained on mt1:reach (1 task), this run asks for reach (1 task)"},
      {{"analyse", "--ckpt", one_ckpt, "--benchmark", "reach"},
       "checkpoint was trained on mt1:reach (1 task), this run asks for reach (1 task)"},
      {{"analyse", "--run", d + "/three", "--benchmark", "mt10"},
       "checkpoint was trained on reach,push,peg-insert-side (3 tasks), this run asks for mt10"},
      {{"export", "--run", m, "--benchmark", "mt10", "--out", d + "/x.safetensors"},
       "checkpoint was trained on mt50 (50 tasks), this run asks for mt10 (10 tasks)"},
      {{"train", "--profile", "tiny", "--benchmark", "mt1:rech", "--run-dir", d + "/bad"},
       "config key 'benchmark' = 'mt1:rech': unknown task 'rech' (did you mean: reach"},
  };
  for (const Refusal& r : refusals) {
    INFO(r.args[0] << " " << r.args[1] << " " << r.args[2]);
    std::remove((d + "/err.txt").c_str());
    CHECK(run_main(r.args, d) == 2);
    const std::string err = slurp(d + "/err.txt");
    CHECK_MESSAGE(err.find(r.expect) != std::string::npos, err);
    CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  }
  CHECK_FALSE(util::file_exists(d + "/bad/config.json"));

  // a checkpoint and config.json from before the record and the key: MT10; it still resumes
  // (the learning hash left the key out) and evaluates, and refuses another benchmark
  {
    const std::string latest = app::read_latest(d + "/def/ckpt");
    app::CheckpointReader r(latest);
    app::CheckpointWriter w;
    w.header = r.header;
    for (const std::string& name : r.names()) {
      if (name == "benchmark") continue;
      std::string bytes = r.section_bytes(name);
      if (name == "config") {
        nlohmann::json cj = nlohmann::json::parse(r.section("config").get_string());
        cj.erase("benchmark");
        util::ByteWriter b;
        b.put_string(cj.dump());
        w.add(name, b.bytes());
        continue;
      }
      w.add(name, std::vector<uint8_t>(bytes.begin(), bytes.end()));
    }
    w.write(latest);
    nlohmann::json cfg = nlohmann::json::parse(slurp(d + "/def/config.json"));
    cfg.erase("benchmark");
    std::ofstream(d + "/def/config.json") << cfg.dump(2) << "\n";
    app::CheckpointReader old(latest);
    CHECK_FALSE(old.has("benchmark"));
    CHECK(app::checkpoint_benchmark(old, app::checkpoint_config(old)).text() == "mt10");
    std::remove((d + "/err.txt").c_str());
    CHECK(run_main({"eval", "--ckpt", latest, "--episodes", "1", "--benchmark", "mt50"}, d) == 2);
    CHECK(slurp(d + "/err.txt")
              .find("checkpoint was trained on mt10 (10 tasks), this run asks "
                    "for mt50 (50 tasks)") != std::string::npos);
    CHECK(run_main({"eval", "--ckpt", latest, "--episodes", "1"}, d) == 0);
    CHECK_MESSAGE(run_main({"train", "--resume", d + "/def", "--env-steps", "700"}, d) == 0,
                  slurp(d + "/err.txt"));
  }
}
