// sweep: run a plan's grid of training runs locally (N at a time) or as a Slurm job array, show
// its state, or run one of its points (a Slurm array element). docs/sweeps.md has the plan format.
#include <cstdio>
#include <string>

#include <cxxopts.hpp>

#include "cli/commands.h"
#include "sweep/plan.h"
#include "sweep/point_state.h"
#include "sweep/runner.h"
#include "sweep/slurm.h"
#include "util/error.h"
#include "util/fs.h"

namespace app {

int cmd_sweep(int argc, char** argv) {
  cxxopts::Options opts(
      "paco_mt10 sweep",
      "Run a sweep plan's grid of training runs (docs/sweeps.md).\n"
      "  sweep --plan PLAN.json [--launcher local|slurm]   run or submit it\n"
      "  sweep --status --dir SWEEP_DIR                     each point's state\n"
      "  sweep --check --plan PLAN.json                     check it, list the points");
  opts.add_options()("plan", "the sweep plan (JSON)", cxxopts::value<std::string>())(
      "dir", "a sweep folder (its plan.json is the plan)", cxxopts::value<std::string>())(
      "launcher", "local | slurm", cxxopts::value<std::string>()->default_value("local"))(
      "parallel", "local: points at a time", cxxopts::value<int>()->default_value("1"))(
      "threads",
      "local: threads in all, split between the points (default: the machine's "
      "cores); with --point: the point's",
      cxxopts::value<int>()->default_value("0"))(
      "retry-failed", "run (or submit) the points that failed before too")(
      "status", "print each point's state and exit")(
      "check", "check the plan, list its points and exit (nothing is written)")(
      "point", "run only the point with this index (what a Slurm array element runs)",
      cxxopts::value<int>())("h,help", "show the flags");
  opts.add_options("slurm")("partition", "sbatch --partition", cxxopts::value<std::string>())(
      "account", "sbatch --account", cxxopts::value<std::string>())(
      "time", "sbatch --time (the time limit of one element, e.g. 04:00:00)",
      cxxopts::value<std::string>())("cpus-per-task", "CPUs (and trainer threads) of one element",
                                     cxxopts::value<int>())(
      "mem", "memory of one element, e.g. 4G (default: from the learners' memory plans)",
      cxxopts::value<std::string>())("signal-s", "SIGTERM this many seconds before the time limit",
                                     cxxopts::value<int>())(
      "max-running", "at most this many elements at a time (0: no limit)", cxxopts::value<int>())(
      "no-submit", "write the sbatch script only");
  // what a Slurm element runs as its signal step (srun): not for users, so not in --help
  opts.add_options("internal")("relay-term-to", "relay the job steps' SIGTERM to this pid",
                               cxxopts::value<long>());
  cxxopts::ParseResult a;
  try {
    a = opts.parse(argc, argv);
  } catch (const std::exception& e) {
    util::fail("sweep: %s", e.what());
  }
  if (a.count("help")) {
    std::printf("%s", opts.help({"", "slurm"}).c_str());
    return 0;
  }
  if (!a.unmatched().empty())
    util::fail("sweep: unexpected argument '%s'", a.unmatched()[0].c_str());
  if (a.count("relay-term-to")) {
    const long pid = a["relay-term-to"].as<long>();
    if (pid < 2) util::fail("--relay-term-to %ld: expected the pid of a sweep element", pid);
    return sweep::relay_term((pid_t)pid);
  }
  if (a.count("plan") == a.count("dir"))
    util::fail(
        "sweep: give the plan (--plan PLAN.json) or a sweep folder (--dir SWEEP_DIR), one of them");
  const std::string dir = a.count("dir") ? a["dir"].as<std::string>() : "";
  if (!dir.empty() && !util::file_exists(dir + "/plan.json"))
    util::fail("sweep: %s/plan.json: missing (is %s a sweep folder?)", dir.c_str(), dir.c_str());
  const sweep::Plan plan =
      sweep::load_plan(dir.empty() ? a["plan"].as<std::string>() : dir + "/plan.json", dir);

  if (a.count("check")) {
    std::printf("%s: %zu points into %s%s\n", plan.path.c_str(), plan.points.size(),
                plan.dir.c_str(),
                plan.stop_relaunch.enabled
                    ? util::fmt("; stop-relaunch: at most %d relaunches, seeds s + r x %lld",
                                plan.stop_relaunch.max_relaunches,
                                (long long)plan.stop_relaunch.seed_offset)
                          .c_str()
                    : "");
    std::printf("  %-5s %-36s %-8s %-12s %s\n", "index", "point", "seed", "env_steps",
                "learner memory (MiB)");
    for (const sweep::Point& p : plan.points)
      std::printf("  %-5d %-36s %-8lld %-12lld %.1f\n", p.index, p.name.c_str(), (long long)p.seed,
                  (long long)p.env_steps, p.planned_bytes / 1048576.0);
    return 0;
  }
  if (a.count("status")) {
    sweep::print_status(plan, stdout);
    return 0;
  }

  sweep::RunOptions ro;
  ro.parallel = a["parallel"].as<int>();
  ro.threads = a["threads"].as<int>();
  ro.retry_failed = a.count("retry-failed") > 0;
  if (ro.threads < 0)
    util::fail("--threads %d: expected at least 1 (or 0: the machine's cores)", ro.threads);
  if (a.count("point")) {
    // one point, in the foreground: what each Slurm array element runs
    ro.only = {a["point"].as<int>()};
    ro.parallel = 1;
    ro.retry_failed = true;
    ro.slurm_element = true;
    return sweep::run_points(plan, ro);
  }
  const std::string launcher = a["launcher"].as<std::string>();
  if (launcher == "local") return sweep::run_points(plan, ro);
  if (launcher != "slurm") util::fail("--launcher '%s': expected local or slurm", launcher.c_str());
  sweep::SlurmOptions so = plan.slurm;
  if (a.count("partition")) so.partition = a["partition"].as<std::string>();
  if (a.count("account")) so.account = a["account"].as<std::string>();
  if (a.count("time")) so.time = a["time"].as<std::string>();
  if (a.count("cpus-per-task")) so.cpus_per_task = a["cpus-per-task"].as<int>();
  if (a.count("mem")) so.mem = a["mem"].as<std::string>();
  if (a.count("signal-s")) so.signal_s = a["signal-s"].as<int>();
  if (a.count("max-running")) so.max_running = a["max-running"].as<int>();
  if (so.cpus_per_task < 1) util::fail("--cpus-per-task %d: expected at least 1", so.cpus_per_task);
  if (so.signal_s < 0) util::fail("--signal-s %d: expected 0 or more", so.signal_s);
  if (so.max_running < 0) util::fail("--max-running %d: expected 0 or more", so.max_running);
  if (!so.mem.empty() && !sweep::check_mem_text(so.mem))
    util::fail("--mem '%s': expected a size as sbatch --mem takes it (4000M, 4G)", so.mem.c_str());
  for (const std::string* t : {&so.partition, &so.account, &so.time})
    if (t->find_first_of("\n\r'\"`$\\ ") != std::string::npos)
      util::fail("sweep: '%s': spaces, quotes, '$', '`' and '\\' are not allowed in Slurm options",
                 t->c_str());
  return sweep::submit_slurm(plan, so, !a.count("no-submit"), ro.retry_failed);
}

}  // namespace app
