// point.json, the sweep folder and `sweep --status`.
#include "sweep/point_state.h"

#include <algorithm>
#include <ctime>
#include <fstream>
#include <iterator>
#include <map>

#include "run/checkpoint.h"
#include "sweep/process.h"
#include "util/error.h"
#include "util/fs.h"

namespace sweep {

namespace {

std::string now_text() {
  std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%S%z", std::localtime(&now));
  return date;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

const char* kStates[] = {"pending", "running", "finished", "failed", "relaunched"};

}  // namespace

PointState read_state(const Plan& plan, const Point& p) {
  PointState s;
  s.point = p.name;
  s.method = p.method;
  s.seed = p.seed;
  const std::string path = point_dir(plan, p) + "/point.json";
  if (!util::file_exists(path)) {
    s.seeds_tried = {p.seed};
    return s;
  }
  try {
    const nlohmann::json j = nlohmann::json::parse(slurp(path));
    s.seeds_tried = j.at("seeds_tried").get<std::vector<int64_t>>();
    s.relaunches = j.at("relaunches").get<int>();
    s.state = j.at("state").get<std::string>();
    s.reason = j.at("reason").get<std::string>();
    s.env_steps = j.at("env_steps").get<int64_t>();
    s.requeues = j.value("requeues", 0);
    s.slurm_job = j.value("slurm_job", std::string());
  } catch (const std::exception& e) {
    const std::string m = e.what();
    util::fail("%s: not a point state written by a sweep (%s)", path.c_str(), m.c_str());
  }
  bool known = false;
  for (const char* k : kStates) known = known || s.state == k;
  if (!known) util::fail("%s: unknown state '%s'", path.c_str(), s.state.c_str());
  if (s.seeds_tried.empty()) s.seeds_tried = {p.seed};
  return s;
}

void write_state(const Plan& plan, const Point& p, const PointState& s) {
  const nlohmann::json j = {{"point", p.name},
                            {"method", p.method},
                            {"seed", p.seed},
                            {"seeds_tried", s.seeds_tried},
                            {"relaunches", s.relaunches},
                            {"state", s.state},
                            {"reason", s.reason},
                            {"env_steps", s.env_steps},
                            {"requeues", s.requeues},
                            {"slurm_job", s.slurm_job},
                            {"updated", now_text()}};
  const std::string text = j.dump(1) + "\n";
  util::write_file_atomic(point_dir(plan, p) + "/point.json", text.data(), text.size());
}

int64_t checkpoint_steps(const std::string& run_dir) {
  const std::string latest = app::read_latest(run_dir + "/ckpt");
  if (latest.empty() || !util::file_exists(latest)) return -1;
  // .../ckpt-000001500000.bin
  const size_t at = latest.rfind("ckpt-");
  if (at == std::string::npos) return -1;
  int64_t steps = 0;
  size_t i = at + 5, digits = 0;
  for (; i < latest.size() && latest[i] >= '0' && latest[i] <= '9'; ++i, ++digits)
    steps = steps * 10 + (latest[i] - '0');
  return digits > 0 ? steps : -1;
}

std::string point_lock_path(const Plan& plan, const Point& p) {
  return point_dir(plan, p) + "/.sweep.lock";
}

void prepare_sweep_dir(const Plan& plan) {
  util::make_dirs(plan.dir + "/runs");
  const std::string copy = plan.dir + "/plan.json";
  if (util::file_exists(copy)) {
    nlohmann::json before;
    try {
      before = nlohmann::json::parse(slurp(copy));
    } catch (const std::exception&) {
      util::fail("%s: not valid JSON (the sweep folder's copy of its plan)", copy.c_str());
    }
    // the folder is given by the command line or the plan: compare the rest
    nlohmann::json a = before, b = plan.json;
    a.erase("dir");
    b.erase("dir");
    if (a != b)
      util::fail(
          "%s holds another plan than %s (a sweep folder runs one plan: start a new "
          "folder, or remove the sweep)",
          copy.c_str(), plan.path.c_str());
  } else {
    util::write_file_atomic(copy, plan.text.data(), plan.text.size());
  }
  for (const Point& p : plan.points) {
    util::make_dirs(point_dir(plan, p));
    if (!util::file_exists(point_dir(plan, p) + "/point.json"))
      write_state(plan, p, read_state(plan, p));
  }
}

void print_status(const Plan& plan, std::FILE* out) {
  std::map<std::string, int> count;
  std::vector<std::string> lines;
  size_t width = 5;
  for (const Point& p : plan.points) width = std::max(width, p.name.size());
  for (const Point& p : plan.points) {
    const PointState s = read_state(plan, p);
    const int64_t steps = checkpoint_steps(point_dir(plan, p));
    std::string state = s.state, text;
    if (s.state == "finished") {
      text = util::fmt("finished at %lld env steps", (long long)s.env_steps);
    } else if (s.state == "failed") {
      text = "failed: " + s.reason;
    } else if (s.state == "running") {
      if (lock_in_use(point_lock_path(plan, p))) {
        text = steps >= 0 ? util::fmt("running: %lld of %lld env steps checkpointed",
                                      (long long)steps, (long long)p.env_steps)
                          : util::fmt("running: no checkpoint yet (of %lld env steps)",
                                      (long long)p.env_steps);
      } else {
        // written as running by a process that is gone (killed): the next launch resumes it
        state = "stopped";
        text = steps >= 0 ? util::fmt(
                                "stopped (its process ended without a word): resumes at "
                                "%lld env steps",
                                (long long)steps)
                          : "stopped (its process ended without a word, before a checkpoint)";
      }
    } else {
      text = s.state;
      if (steps >= 0)
        text += util::fmt(" (resumes at %lld of %lld env steps)", (long long)steps,
                          (long long)p.env_steps);
      if (!s.reason.empty()) text += ": " + s.reason;
    }
    if (s.relaunches > 0) {
      std::string seeds;
      for (int64_t v : s.seeds_tried) seeds += (seeds.empty() ? "" : ", ") + std::to_string(v);
      text += util::fmt(" [relaunched %d x; seeds %s]", s.relaunches, seeds.c_str());
    }
    if (s.requeues > 0) text += util::fmt(" [requeued %d x]", s.requeues);
    count[state]++;
    lines.push_back(util::fmt("  %-*s  %s", (int)width, p.name.c_str(), text.c_str()));
  }
  std::string counts;
  for (const char* k : {"finished", "running", "pending", "relaunched", "stopped", "failed"})
    if (count[k] > 0) counts += util::fmt("%s%d %s", counts.empty() ? "" : ", ", count[k], k);
  std::fprintf(out, "sweep %s: %zu points: %s\n", plan.dir.c_str(), plan.points.size(),
               counts.c_str());
  const std::string jobs = slurp(plan.dir + "/slurm/jobs.txt");
  if (!jobs.empty()) {
    std::string last = jobs.substr(0, jobs.size() - 1);
    last = last.substr(last.rfind('\n') == std::string::npos ? 0 : last.rfind('\n') + 1);
    std::fprintf(out, "last Slurm submission: %s\n", last.c_str());
  }
  for (auto& l : lines) std::fprintf(out, "%s\n", l.c_str());
}

}  // namespace sweep
