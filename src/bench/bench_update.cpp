// bench update: updates/s of the PaCo-SAC update on the paper's shapes (MT10: 10 tasks x 128 rows,
// 3 x 400 hidden, K = 5 AC-shared; --benchmark mt50: 50 tasks x 128 rows, K = 20) and of the other
// presets asked for (MT-SAC, MH-SAC, ...), at each thread count, with the time per phase, achieved
// GEMM GFLOP/s, peak RSS, and a bare sgemm probe of the same shapes measured in the same run (what
// the GEMM work could reach).
#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <cxxopts.hpp>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <time.h>

#include "run/checkpoint.h"
#include "cli/commands.h"
#include "bench/nn_kernels.h"
#include "bench/peers.h"
#include "env/benchmark.h"
#include "nn/bf16_gemm.h"
#include "nn/gemm.h"
#include "nn/tile_gemm.h"
#include "paco/agent.h"
#include "paco/config.h"
#include "paco_git_commit.h"  // generated at build time
#include "sac/replay.h"
#include "util/config_table.h"
#include "util/error.h"
#include "util/fs.h"
#include "util/stats.h"
#include "util/clock.h"

namespace app {

namespace {

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

struct Result {
  std::string preset, precision;
  int threads = 1;
  int K = 0, batch_rows = 0;  // the learner's parameter sets and its update batch
  double updates_per_s = 0, ms_per_update = 0, gemm_gflop = 0, achieved = 0, probe = 0, rss = 0;
  double fma_peak = 0;  // GFLOP/s, the FMA-peak probe on the same threads
  // CPU time: ms of the process's CPU (all threads) per update, and one core's FMA peak per CPU
  // second (the load-robust pair: a preempted thread's wait counts in neither)
  double cpu_ms_per_update = 0, fma_peak_cpu = 0;
  double bf16_peak = 0;  // GFLOP/s, the bf16 dot-product peak (bf16 runs only)
  double ms_min = 0, ms_max = 0;
  paco::PhaseTimes phases;  // mean per update
  double sample_ms = 0;     // replay sampling (not part of update())
};

// the learner configuration of one measurement: the preset on num_tasks tasks (the paper's
// defaults for that many: paco::paper_K, K = 20 at MT50), then the --set assignments (learner
// keys without the "sac." prefix); bad keys or values throw util::Error
paco::Config learner_config(const std::string& preset, int num_tasks,
                            const std::vector<std::string>& sets) {
  paco::Config cfg;
  cfg.num_tasks = num_tasks;
  paco::apply_preset(preset, &cfg);
  util::ConfigTable table;
  paco::add_fields(table, &cfg, "");
  for (const std::string& kv : sets) table.apply_assignment(kv);
  paco::validate(cfg);
  return cfg;
}

Result run_one(const std::string& preset, const std::string& precision, int threads, int updates,
               int warmup, uint64_t seed, int num_tasks, const std::vector<std::string>& sets) {
  omp_set_num_threads(threads);
  paco::Config cfg = learner_config(preset, num_tasks, sets);
  cfg.seed = seed;
  cfg.precision = precision;
  paco::Agent agent(cfg);
  // a small replay of random transitions, 2000 per task (sampling is timed as its own phase)
  sac::Replay replay(cfg.num_tasks, cfg.obs_dim, cfg.act_dim, 2000 * cfg.num_tasks, seed);
  {
    util::Rng r = util::Rng::stream(seed, "bench-data");
    std::vector<float> o(cfg.obs_dim), a(cfg.act_dim), o2(cfg.obs_dim);
    for (int t = 0; t < cfg.num_tasks; ++t)
      for (int i = 0; i < 2000; ++i) {
        for (auto& x : o) x = (float)r.normal();
        for (auto& x : o2) x = (float)r.normal();
        for (auto& x : a) x = (float)r.uniform(-1, 1);
        replay.add(t, o.data(), a.data(), (float)r.uniform(0, 10), o2.data(), false);
      }
  }
  sac::Batch batch;
  batch.resize(cfg.num_tasks, cfg.batch_per_task, cfg.obs_dim, cfg.act_dim);
  for (int i = 0; i < warmup; ++i) {
    replay.sample(&batch);
    agent.update(batch);
  }
  Result res;
  res.K = cfg.K;
  res.batch_rows = cfg.num_tasks * cfg.batch_per_task;
  res.preset = preset;
  res.precision = precision;
  res.threads = threads;
  std::vector<double> per;
  paco::PhaseTimes sum;
  double sample_sum = 0, cpu_ms_sum = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < updates; ++i) {
    const auto s0 = std::chrono::steady_clock::now();
    replay.sample(&batch);
    sample_sum +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - s0).count();
    timespec c0, c1;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
    agent.update(batch);
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
    cpu_ms_sum += 1e3 * (double)(c1.tv_sec - c0.tv_sec) + 1e-6 * (double)(c1.tv_nsec - c0.tv_nsec);
    const paco::PhaseTimes& p = agent.last_phase_times();
    sum.compose += p.compose;
    sum.critic += p.critic;
    sum.actor += p.actor;
    sum.alpha += p.alpha;
    sum.target += p.target;
    sum.reset += p.reset;
    sum.total += p.total;
    per.push_back(p.total);
  }
  const double wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  // updates/s over the update() calls alone (sampling reported separately)
  res.ms_per_update = sum.total / updates;
  res.updates_per_s = 1000.0 / res.ms_per_update;
  std::sort(per.begin(), per.end());
  res.ms_min = per.front();
  res.ms_max = per.back();
  res.phases.compose = sum.compose / updates;
  res.phases.critic = sum.critic / updates;
  res.phases.actor = sum.actor / updates;
  res.phases.alpha = sum.alpha / updates;
  res.phases.target = sum.target / updates;
  res.phases.reset = sum.reset / updates;
  res.phases.total = sum.total / updates;
  res.sample_ms = sample_sum / updates;
  (void)wall_ms;
  res.gemm_gflop = agent.gemm_flops_per_update() / 1e9;
  res.achieved = res.gemm_gflop * res.updates_per_s;
  // the bare sgemm probe on this preset's shapes, same thread count
  nn::BenchShapes sh;
  sh.T = cfg.num_tasks;
  sh.rows = cfg.batch_per_task;
  sh.K = cfg.K;
  sh.hidden = cfg.hidden;
  sh.layers = cfg.hidden_layers;
  sh.actor_in = agent.actor().layer_shape(0).in;
  sh.actor_out = 2 * cfg.act_dim;
  sh.critic_in = agent.critic(0).layer_shape(0).in;
  sh.critic_out = 1;
  res.probe = nn::sgemm_probe_gflops(sh, 10);
  res.fma_peak = nn::fma_peak_gflops();
  res.cpu_ms_per_update = cpu_ms_sum / updates;
  res.fma_peak_cpu = nn::fma_peak_gflops_per_cpu_second();
  if (precision == "bf16") res.bf16_peak = nn::bf16_dot_peak_gflops();
  res.rss = util::peak_rss_mb();
  return res;
}

// the update peers a `--peer` list names: torch2 = PyTorch 2 (run/peers/torch2_update.py in the
// peers' venv) eager and torch.compile; torch1.13 = Debian's PyTorch (../shared/peers/
// torch_paco_update.py or the script given by path) under /usr/bin/python3
struct UpdatePeer {
  std::string name;    // "torch2-eager" | "torch2-compile" | "torch1.13"
  std::string script;  // the script it runs
};

std::vector<UpdatePeer> parse_update_peers(const std::string& list) {
  std::vector<UpdatePeer> peers;
  const std::string debian = std::string(PACO_SOURCE_DIR) + "/../shared/peers/torch_paco_update.py";
  bool with_debian = false;
  std::string debian_script = debian;
  for (const std::string& item : split_commas(list)) {
    if (item == "torch2" || item == "torch2-eager" || item == "torch2-compile") {
      peers_python();  // no venv: one line now, before any timing
      if (item != "torch2-compile")
        peers.push_back({"torch2-eager", peers_script("torch2_update.py")});
      if (item != "torch2-eager")
        peers.push_back({"torch2-compile", peers_script("torch2_update.py")});
      with_debian = true;  // the Debian PyTorch 1.13 peer stays beside it
    } else if (item == "torch1.13") {
      with_debian = true;
    } else if (item.size() > 3 && item.compare(item.size() - 3, 3, ".py") == 0) {
      with_debian = true;  // a path to the PyTorch 1.13 script
      debian_script = item;
    } else {
      util::fail(
          "bench update: --peer '%s' is not torch2, torch2-eager, torch2-compile, torch1.13 "
          "or a path to torch_paco_update.py",
          item.c_str());
    }
  }
  if (with_debian) {
    if (access(debian_script.c_str(), R_OK) == 0)
      peers.push_back({"torch1.13", debian_script});
    else
      std::printf("# peer torch1.13: no script at %s (skipped)\n", debian_script.c_str());
  }
  return peers;
}

// run one peer for a preset on a budget of `threads` cores in the documented environment (the
// malloc settings keep PyTorch's freed memory mapped; OPENBLAS_CORETYPE is unset for its own
// command) and return its best rate there: torch1.13 with one torch thread (+ 2 BLAS threads on 2
// cores: its best, its pthread BLAS oversubscribes otherwise), torch2 the best of 1..threads
PeerResult run_update_peer(const UpdatePeer& peer, const std::string& preset, int repeats,
                           int threads) {
  std::string algo;
  if (preset == "paco") algo = "--algo paco";
  if (preset == "mt-sac") algo = "--algo mtsac";
  if (algo.empty()) return PeerResult{};
  std::string cmd =
      std::string(std::getenv("PACO_OMP_WAIT_DEFAULTED") ? "env -u OMP_WAIT_POLICY " : "") +
      "env -u OPENBLAS_CORETYPE MALLOC_MMAP_THRESHOLD_=4294967296 "
      "MALLOC_TRIM_THRESHOLD_=4294967296 MALLOC_TOP_PAD_=536870912 ";
  if (peer.name == "torch1.13") {
    cmd += "CPUGUARD=0 /usr/bin/python3 '" + peer.script + "' " + algo +
           (preset == "paco" ? " --layer compose" : "") + " --threads 1 --blas-threads " +
           std::to_string(threads) + " --repeats " + std::to_string(repeats);
    PeerResult r = run_peer_command(cmd, "median_updates/s");
    r.threads = 1;  // one torch thread (its BLAS gets `threads`)
    return r;
  }
  std::string options = "1";
  for (int t = 2; t <= threads; ++t) options += "," + std::to_string(t);
  cmd += "'" + peers_python() + "' '" + peer.script + "' " + algo + " --mode " +
         (peer.name == "torch2-compile" ? "compile" : "eager") + " --threads-options " + options +
         " --repeats " + std::to_string(repeats);
  return run_peer_command(cmd, "median_updates/s");
}

}  // namespace

int bench_update(int argc, char** argv) {
  cxxopts::Options opts("paco_mt10 bench update",
                        "updates/s of the PaCo-SAC update on the paper's shapes");
  opts.add_options()("json", "write the results as JSON to FILE", cxxopts::value<std::string>())(
      "benchmark",
      "the task count of the update: mt10 (10 tasks), mt50 (50 tasks; PaCo layouts at the "
      "paper's K = 20 unless --set K=...), mt1:<task> or a comma list of task names",
      cxxopts::value<std::string>()->default_value("mt10"))(
      "set", "learner key=value after the preset (keys without sac., e.g. K=10)",
      cxxopts::value<std::vector<std::string>>())(
      "presets", "comma-separated presets",
      cxxopts::value<std::string>()->default_value("paco,mt-sac"))(
      "precision",
      "comma-separated GEMM precisions: fp32 (the paper's), bf16 (opt-in, needs AVX-512 BF16 "
      "to be fast)",
      cxxopts::value<std::string>()->default_value("fp32"))(
      "threads", "comma-separated OpenMP thread counts",
      cxxopts::value<std::string>()->default_value("1,2"))(
      "updates", "timed updates per configuration", cxxopts::value<int>()->default_value("30"))(
      "warmup", "untimed updates first", cxxopts::value<int>()->default_value("3"))(
      "seed", "seed", cxxopts::value<uint64_t>()->default_value("1"))(
      "peer",
      "also run these peers right after ours and report our ratios: torch2 (PyTorch 2 eager and "
      "torch.compile, run/peers/ venv; the Debian PyTorch 1.13 peer runs beside it), "
      "torch2-eager, torch2-compile, torch1.13, or a path to torch_paco_update.py",
      cxxopts::value<std::string>())("peer-repeats", "repeats of the peer",
                                     cxxopts::value<int>()->default_value("3"))("h,help",
                                                                                "this help");
  cxxopts::ParseResult a;
  try {
    a = opts.parse(argc, argv);
  } catch (const std::exception& e) {
    util::fail("bench update: %s", e.what());
  }
  if (a.count("help")) {
    std::printf("%s\n", opts.help().c_str());
    return 0;
  }
  if (!a.unmatched().empty())
    util::fail("bench update: unexpected argument '%s'", a.unmatched()[0].c_str());
  // a bad --json path fails now, not after the measurement
  if (a.count("json")) util::check_output_path(a["json"].as<std::string>(), "bench update");
  const int updates = a["updates"].as<int>(), warmup = a["warmup"].as<int>();
  if (updates < 1 || warmup < 0) util::fail("bench update: --updates must be >= 1, --warmup >= 0");
  std::vector<int> threads;
  for (const auto& s : split_list(a["threads"].as<std::string>())) {
    int t = 0;
    try {
      t = std::stoi(s);
    } catch (...) {
      util::fail("bench update: --threads '%s' is not a list of integers", s.c_str());
    }
    if (t < 1 || t > 256) util::fail("bench update: thread count %d out of range [1, 256]", t);
    threads.push_back(t);
  }
  const std::vector<UpdatePeer> peers =
      a.count("peer") ? parse_update_peers(a["peer"].as<std::string>()) : std::vector<UpdatePeer>{};
  const env::Benchmark bench = env::Benchmark::parse(a["benchmark"].as<std::string>());
  const int num_tasks = bench.size();
  if (!peers.empty() && bench.text() != "mt10")
    util::fail("bench update: --peer runs the MT10 shapes only (--benchmark mt10)");
  const std::vector<std::string> sets =
      a.count("set") ? a["set"].as<std::vector<std::string>>() : std::vector<std::string>{};
  const auto presets = split_list(a["presets"].as<std::string>());
  for (const auto& p : presets) learner_config(p, num_tasks, sets);  // bad names fail now
  const auto precisions = split_list(a["precision"].as<std::string>());
  for (const auto& p : precisions)
    if (p != "fp32" && p != "bf16")
      util::fail("bench update: --precision '%s' is not fp32 or bf16", p.c_str());

  {
    const paco::Config shape =
        learner_config(presets.empty() ? "paco" : presets[0], num_tasks, sets);
    std::printf(
        "# bench update: %s, %d timed updates (+%d warm-up) per configuration; batch %d x %d, "
        "%d x %d hidden; numbers are noisy on a shared machine\n",
        bench.text().c_str(), updates, warmup, num_tasks, shape.batch_per_task, shape.hidden_layers,
        shape.hidden);
  }
  std::printf("%-16s %4s %3s %9s %8s %8s %9s %9s %7s %8s | %7s %7s %7s %6s %6s %6s %6s\n", "preset",
              "prec", "thr", "upd/s", "ms/upd", "GFLOP/u", "GFLOP/s", "probe", "FMApeak", "rss_MB",
              "compose", "critic", "actor", "alpha", "target", "reset", "sample");
  nlohmann::json out;
  out["git_commit"] = PACO_GIT_COMMIT;
  out["benchmark"] = bench.text();
  out["num_tasks"] = num_tasks;
  out["set"] = sets;
  out["kernels"] = nn::tile_gemm_isa();                  // the layers' own GEMM kernels
  out["sgemm_probe_backend"] = nn::gemm_backend_name();  // what the bare-sgemm probe ran on
  const char* wait = std::getenv("OMP_WAIT_POLICY");
  out["omp_wait_policy"] = wait ? wait : "runtime default";
  out["bf16_native"] = nn::bf16_native();
  out["results"] = nlohmann::json::array();
  for (const auto& p : presets)
    for (int t : threads) {
      std::vector<PeerResult> peer_rates;  // measured once per preset and thread count
      for (size_t pi = 0; pi < precisions.size(); ++pi) {
        const Result r = run_one(p, precisions[pi], t, updates, warmup, a["seed"].as<uint64_t>(),
                                 num_tasks, sets);
        std::printf(
            "%-16s %4s %3d %9.2f %8.2f %8.3f %9.1f %9.1f %7.0f %8.0f | %7.2f %7.2f %7.2f %6.3f "
            "%6.2f "
            "%6.3f %6.2f\n",
            r.preset.c_str(), r.precision.c_str(), r.threads, r.updates_per_s, r.ms_per_update,
            r.gemm_gflop, r.achieved, r.probe, r.fma_peak, r.rss, r.phases.compose, r.phases.critic,
            r.phases.actor, r.phases.alpha, r.phases.target, r.phases.reset, r.sample_ms);
        std::printf(
            "%-16s %4s %3d   CPU time: %.1f ms/upd, fraction of the FMA peak %.3f (wall: "
            "%.3f)\n",
            r.preset.c_str(), r.precision.c_str(), r.threads, r.cpu_ms_per_update,
            r.gemm_gflop / (r.cpu_ms_per_update / 1e3) / r.fma_peak_cpu, r.achieved / r.fma_peak);
        std::fflush(stdout);
        nlohmann::json j;
        j["preset"] = r.preset;
        j["precision"] = r.precision;
        j["threads"] = r.threads;
        j["K"] = r.K;
        j["batch_rows"] = r.batch_rows;
        j["updates_per_s"] = r.updates_per_s;
        j["ms_per_update"] = r.ms_per_update;
        j["ms_per_update_min"] = r.ms_min;
        j["ms_per_update_max"] = r.ms_max;
        j["gemm_gflop_per_update"] = r.gemm_gflop;
        j["achieved_gflops"] = r.achieved;
        j["sgemm_probe_gflops"] = r.probe;
        // the machine's FMA peak on these threads, measured in this run: the bound on GEMM work
        j["fma_peak_gflops"] = r.fma_peak;
        j["fraction_of_fma_peak"] = r.achieved / r.fma_peak;
        j["updates_per_s_bound_at_fma_peak"] = r.fma_peak / r.gemm_gflop;
        // bf16: the dot-product peak bounds the bf16 GEMMs (most, not all, of the work: input
        // layers and heads stay fp32)
        if (r.precision == "bf16") {
          j["bf16_dot_peak_gflops"] = r.bf16_peak;
          j["fraction_of_bf16_dot_peak"] = r.achieved / r.bf16_peak;
        }
        // the same fraction in CPU time (load-robust): GEMM GFLOP per CPU second of the update's
        // threads against one core's FMA peak per CPU second (an idle-spinning thread counts as
        // busy, a sleeping one does not)
        j["cpu_ms_per_update"] = r.cpu_ms_per_update;
        j["fma_peak_gflops_per_cpu_second"] = r.fma_peak_cpu;
        j["fraction_of_fma_peak_cpu_time"] =
            r.gemm_gflop / (r.cpu_ms_per_update / 1e3) / r.fma_peak_cpu;
        j["peak_rss_mb"] = r.rss;
        j["phases_ms"] = {{"compose", r.phases.compose}, {"critic", r.phases.critic},
                          {"actor", r.phases.actor},     {"alpha", r.phases.alpha},
                          {"target", r.phases.target},   {"reset", r.phases.reset},
                          {"replay_sample", r.sample_ms}};
        // the peers right after our run of the same preset (same machine state), each on the
        // same number of cores at its best thread setting there
        if (!peers.empty() && (t == 1 || t == 2)) {
          if (pi == 0) {
            peer_rates.clear();
            for (const UpdatePeer& peer : peers)
              peer_rates.push_back(run_update_peer(peer, p, a["peer-repeats"].as<int>(), t));
          }
          j["peers"] = nlohmann::json::array();
          for (size_t k = 0; k < peers.size(); ++k) {
            const PeerResult& pr = peer_rates[k];
            if (!pr.ok) {
              std::printf("%-16s peer %s: no result (%s)\n", p.c_str(), peers[k].name.c_str(),
                          pr.last_line.empty() ? "no output" : pr.last_line.c_str());
              continue;
            }
            j["peers"].push_back({{"name", peers[k].name},
                                  {"threads", pr.threads},
                                  {"updates_per_s", pr.value},
                                  {"ratio_ours_vs_peer", r.updates_per_s / pr.value}});
            std::printf(
                "%-16s peer %-14s (%d thread%s on %d core%s) %8.2f upd/s -> ours / peer = "
                "%.2f\n",
                p.c_str(), peers[k].name.c_str(), pr.threads, pr.threads == 1 ? "" : "s", t,
                t == 1 ? "" : "s", pr.value, r.updates_per_s / pr.value);
            // the keys of the single-peer runs before (the PyTorch 1.13 peer)
            if (peers[k].name == "torch1.13") {
              j["peer_setting"] = t == 1 ? "1 thread" : "1 thread + BLAS 2";
              j["peer_updates_per_s"] = pr.value;
              j["ratio_vs_peer"] = r.updates_per_s / pr.value;
            }
          }
          std::fflush(stdout);
        }
        out["results"].push_back(j);
      }
    }
  if (a.count("json")) {
    const std::string path = a["json"].as<std::string>(), text = out.dump(2) + "\n";
    util::write_file_atomic(path, text.data(), text.size());
    std::printf("# wrote %s\n", path.c_str());
  }
  return 0;
}

}  // namespace app
