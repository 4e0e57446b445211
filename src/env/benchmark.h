// Benchmark selection: which Meta-World V2 tasks a run uses, in which order, and where their 50
// pre-sampled goal vectors come from.
//
//   "mt10" (the default)  the ten MT10 tasks in MT10 order, goals of MT10(seed=0)
//   "mt50"                the fifty in MT50 order, goals of MT50(seed=0)
//   "mt1:<task>"          one task, goals of MT1(task, seed=0) (that env's stream from seed 0)
//   "a,b,c"               a custom set in the given order, each task's 50 goals of MT50(seed=0)
//                         (so a list of the ten MT10 names is not "mt10": its goals differ)
//
// Names are Meta-World's without "-v2" (the suffix is accepted); unknown or repeated names are
// one-line util::Error messages that suggest near names.
#pragma once
#include <string>
#include <vector>

namespace env {

class Benchmark {
 public:
  // where the goal vectors come from
  enum class Goals { mt10, mt50, mt1 };

  // MT10
  Benchmark();
  // parse one of the forms above (case and surrounding spaces ignored); bad text throws
  static Benchmark parse(const std::string& text);

  // the canonical spelling ("mt10", "mt50", "mt1:reach", "reach,push"): parse(text()) is *this
  const std::string& text() const { return text_; }
  // the task names in benchmark order (without "-v2")
  const std::vector<std::string>& tasks() const { return tasks_; }
  int size() const { return (int)tasks_.size(); }
  // the position of a task in the list ("-v2" optional), -1 if it is not in it
  int index(const std::string& name) const;
  Goals goals() const { return goals_; }
  // "MT10(seed=0)", "MT50(seed=0)" or "MT1(reach, seed=0)"
  std::string goals_text() const;
  // every task's 50 goal vectors: (size() x 50, 6) doubles, row t * 50 + g, unused slots 0
  std::vector<double> task_vectors() const;
  // the listed tasks whose code is not linked into this build, in list order
  std::vector<std::string> unavailable() const;

  bool operator==(const Benchmark& o) const { return text_ == o.text_; }
  bool operator!=(const Benchmark& o) const { return !(*this == o); }

 private:
  std::string text_;
  std::vector<std::string> tasks_;
  Goals goals_ = Goals::mt10;
};

// the benchmark's task list and goal vectors in the CSV format of Meta-World's seed-0 vector files
// (../shared/spec/mt50_seed0_task_vectors.csv): header "env,index,v0,v1,v2,v3,v4,v5", one row per
// task and goal ("<name>-v2,<g>," then the used values as Python's repr writes them, empty
// cells for the unused ones), LF line endings
std::string task_vectors_csv(const Benchmark& benchmark);

}  // namespace env
