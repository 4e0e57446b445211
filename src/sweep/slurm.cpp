// The sbatch array script and its submission.
#include "sweep/slurm.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "sweep/point_state.h"
#include "sweep/process.h"
#include "sweep/runner.h"
#include "util/error.h"
#include "util/fs.h"

namespace sweep {

namespace {

// a path as one shell word: '...' with every ' written as '\''
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string first_line(std::string s) {
  const size_t nl = s.find('\n');
  if (nl != std::string::npos) s = s.substr(0, nl);
  return s;
}

}  // namespace

int64_t element_memory_mib(const Plan& plan, const std::vector<int>& points) {
  // the largest point's process (its learner's plan and the rest), with 10 % to spare
  size_t largest = 0;
  for (int i : points) largest = std::max(largest, plan.points[i].process_bytes);
  return (int64_t)std::ceil((double)largest / 1048576.0 * 1.1);
}

std::string array_spec(const std::vector<int>& points, int max_running) {
  std::vector<int> v = points;
  std::sort(v.begin(), v.end());
  std::string s;
  for (size_t i = 0; i < v.size();) {
    size_t j = i;
    while (j + 1 < v.size() && v[j + 1] == v[j] + 1) ++j;
    s += (s.empty() ? "" : ",") + std::to_string(v[i]);
    if (j > i) s += "-" + std::to_string(v[j]);
    i = j + 1;
  }
  if (max_running > 0) s += "%" + std::to_string(max_running);
  return s;
}

std::string sbatch_script(const Plan& plan, const SlurmOptions& o, const std::vector<int>& points,
                          const std::string& exe, const std::string& cwd) {
  for (const std::string* path : {&plan.dir, &cwd})
    if (path->find_first_of(" \t\n'\"$`\\%") != std::string::npos)
      util::fail(
          "slurm: the path '%s' has a space, quote, '$', '%%' or '\\' (sbatch's #SBATCH "
          "lines cannot hold it): use another folder",
          path->c_str());
  std::string name = std::filesystem::path(plan.dir).filename().string();
  for (char& c : name)
    if (!std::isalnum((unsigned char)c) && c != '-' && c != '_' && c != '.') c = '_';
  const std::string mem =
      o.mem.empty() ? std::to_string(element_memory_mib(plan, points)) + "M" : o.mem;
  std::string s;
  s += "#!/bin/bash\n";
  s += "# paco-mt10 sweep " + plan.dir + ": one grid point per array element (written by\n";
  s += "# paco_mt10 sweep --launcher slurm; the points: " + plan.dir +
       "/plan.json, sweep --status)\n";
  s += "#SBATCH --job-name=paco-" + name + "\n";
  s += "#SBATCH --array=" + array_spec(points, o.max_running) + "\n";
  s += "#SBATCH --ntasks=1\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(o.cpus_per_task) + "\n";
  s += "#SBATCH --mem=" + mem + "\n";
  if (!o.time.empty()) s += "#SBATCH --time=" + o.time + "\n";
  if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.account.empty()) s += "#SBATCH --account=" + o.account + "\n";
  // stopped before the time limit or preempted: checkpoint, then requeue (scontrol requeue)
  s += "#SBATCH --requeue\n";
  s += "#SBATCH --signal=B:TERM@" + std::to_string(o.signal_s) + "\n";
  s += "#SBATCH --open-mode=append\n";
  s += "#SBATCH --output=" + plan.dir + "/slurm/%A_%a.out\n";
  s += "#SBATCH --chdir=" + cwd + "\n";
  for (auto& e : o.extra) s += "#SBATCH " + e + "\n";
  s += "# the element's program replaces this shell, so Slurm's batch-step SIGTERM reaches it\n";
  s += "exec " + shell_quote(exe) + " sweep --dir " + shell_quote(plan.dir) +
       " --point \"$SLURM_ARRAY_TASK_ID\" --threads \"${SLURM_CPUS_PER_TASK:-" +
       std::to_string(o.cpus_per_task) + "}\"\n";
  return s;
}

int submit_slurm(const Plan& plan, const SlurmOptions& o, bool submit, bool retry_failed) {
  // the points still to run
  std::vector<int> todo;
  int failed = 0;
  for (const Point& p : plan.points) {
    if (point_finished(plan, p)) continue;
    const PointState s = read_state(plan, p);
    if (s.state == "failed" && !retry_failed) {
      ++failed;
      continue;
    }
    todo.push_back(p.index);
  }
  if (todo.empty()) {
    std::printf(
        "[sweep] %s: nothing to submit: every point finished%s\n", plan.dir.c_str(),
        failed ? util::fmt(" or failed (%d; --retry-failed submits them)", failed).c_str() : "");
    return 0;
  }
  // a job of this sweep still in the queue would run the same points twice
  const std::string jobs_path = plan.dir + "/slurm/jobs.txt";
  const std::string jobs = slurp(jobs_path);
  if (submit && !jobs.empty()) {
    std::string last = jobs.substr(0, jobs.size() - 1);
    last = last.substr(last.rfind('\n') == std::string::npos ? 0 : last.rfind('\n') + 1);
    const std::string job = last.substr(0, last.find(' '));
    std::string out;
    if (run_command({"squeue", "-h", "-j", job, "-o", "%i"}, &out) == 0 && !out.empty())
      util::fail(
          "%s: Slurm job %s of this sweep is still queued or running (squeue -j %s): "
          "wait for it or cancel it (scancel %s) before submitting again",
          plan.dir.c_str(), job.c_str(), job.c_str(), job.c_str());
  }
  prepare_sweep_dir(plan);
  util::make_dirs(plan.dir + "/slurm");
  const std::string script_path = plan.dir + "/slurm/sweep.sbatch";
  const std::string script =
      sbatch_script(plan, o, todo, self_exe(), std::filesystem::current_path().string());
  util::write_file_atomic(script_path, script.data(), script.size());
  if (!submit) {
    std::printf("[sweep] %s written (%zu points; not submitted):\n%s", script_path.c_str(),
                todo.size(), script.c_str());
    return 0;
  }
  std::string out;
  const int rc = run_command({"sbatch", "--parsable", script_path}, &out);
  if (rc < 0) util::fail("slurm: sbatch not found (is this a Slurm login node?)");
  if (rc != 0)
    util::fail("slurm: sbatch %s failed: %s", script_path.c_str(), first_line(out).c_str());
  // --parsable: "JOBID" or "JOBID;CLUSTER"
  std::string job = first_line(out);
  job = job.substr(0, job.find(';'));
  {
    std::time_t now = std::time(nullptr);
    char date[64];
    std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%S%z", std::localtime(&now));
    const std::string line = util::fmt("%s %s array=%s points=%zu\n", job.c_str(), date,
                                       array_spec(todo, o.max_running).c_str(), todo.size());
    const std::string all = jobs + line;
    util::write_file_atomic(jobs_path, all.data(), all.size());
  }
  for (int i : todo) {
    const Point& p = plan.points[i];
    PointState s = read_state(plan, p);
    if (s.state != "relaunched") s.state = "pending";
    s.reason = util::fmt("queued: Slurm job %s, element %d", job.c_str(), i);
    s.slurm_job = job + "_" + std::to_string(i);
    write_state(plan, p, s);
  }
  std::printf(
      "[sweep] submitted Slurm job %s: %zu points (array %s), %d CPUs and %s per "
      "element; follow it with: paco_mt10 sweep --status --dir %s\n",
      job.c_str(), todo.size(), array_spec(todo, o.max_running).c_str(), o.cpus_per_task,
      o.mem.empty() ? (std::to_string(element_memory_mib(plan, todo)) + "M").c_str()
                    : o.mem.c_str(),
      plan.dir.c_str());
  return 0;
}

}  // namespace sweep
