// Summaries of many runs (a sweep's grid points, or any folder of run folders): the runs grouped
// into methods, mean ± sample std over seeds of the evaluation success at every evaluation and at
// the end (overall and per task), Welch t-tests of each method's final success against a
// reference method, the stability counts of every run (loss explosions, maskouts, w-resets, env
// faults), written as summary.json, summary.md and SVG curves.
//
// A run is one ordinary run folder (config.json, eval.csv, events.jsonl, train.csv). In a sweep
// folder (SWEEP/runs/<point>/ with a point.json each) the point names the method, the seed, its
// state and relaunches. Without point.json the method is the run's preset (config.json) plus every
// setting that differs between runs of that preset ("paco sac.K=3"), and without config.json it is
// the folder name less a seed suffix ("paco_s2" -> paco, seed 2). Bad or missing files never stop
// the summary: each is one warning, and the run is counted with what could be read.
#pragma once
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "util/stats.h"

namespace analyse {

// one evaluation row of eval.csv
struct EvalPoint {
  int64_t env_steps = 0;
  double success = 0;        // success_mean
  std::vector<double> task;  // success_<task>, in the run's task order
};

// what a run folder holds, as far as it could be read
struct RunInfo {
  std::string dir, name;  // the folder and its last path part
  std::string method;     // filled by group_runs
  std::string preset;     // config.json's preset ("" without one)
  int64_t seed = -1;      // -1: unknown
  std::string state;      // finished | running | failed | relaunched | pending | stopped
  std::string reason;     // point.json's reason (failed / relaunched)
  int relaunches = 0;
  bool has_point = false, has_config = false;
  nlohmann::json config;      // config.json (empty without one)
  int64_t target_steps = -1;  // the env steps it was to run (-1: unknown)
  int64_t reached_steps = 0;  // the last evaluation's env steps (before --until cuts)
  bool finished = false;
  std::vector<std::string> tasks;
  std::vector<EvalPoint> evals;  // in env-step order, cut at --until
  // stability: task-updates with J > epsilon (events.jsonl), of them masked and reset; the
  // trainer's totals (train.csv's last row) and env faults; the first event's env step
  int64_t explosions = 0, event_masked = 0, event_reset = 0;
  int64_t total_masked = -1, total_resets = -1, env_faults = -1;  // -1: no train.csv
  int64_t first_explosion_steps = -1;
  bool has_events = false;
};

// a method: its runs and the statistics over their seeds
struct CurvePoint {
  int64_t env_steps = 0;
  util::MeanStd success;            // over the runs that reached this evaluation
  std::vector<util::MeanStd> task;  // per task
};
struct MethodSummary {
  std::string name;
  std::vector<int> runs;  // indices into the run list
  int finished = 0, failed = 0, relaunches = 0;
  std::vector<CurvePoint> curve;     // every evaluation step any of its runs reached
  int64_t final_steps = -1;          // the finished runs' last evaluation (the largest if mixed)
  std::vector<double> final_values;  // each finished run's last success_mean
  util::MeanStd final;
  std::vector<util::MeanStd> final_task;
  std::vector<std::string> tasks;
  util::WelchTest welch;  // final success against the reference (invalid for itself)
  int64_t explosions = 0, masked = 0, resets = 0;
};

struct SummaryOptions {
  std::string reference;         // "" : paco if present, else the first method
  int64_t until = 0;             // > 0: ignore evaluations and events after this env step
  std::set<std::string> ignore;  // config keys that do not tell methods apart (run control)
};

struct Summary {
  std::vector<RunInfo> runs;
  std::vector<MethodSummary> methods;  // in the order of their first run
  std::string reference;
  std::string naming;  // how methods were named: "point.json", "config", "folder name" or mixed
  std::vector<std::string> sources, warnings;
};

// the run folders under each source: a run folder itself (it has eval.csv, config.json or
// point.json), SRC/runs/* (a sweep) or SRC/* (a folder of run folders), sorted by name. A source
// that is no folder -> util::Error; subfolders that hold none of those files are skipped.
std::vector<std::string> find_run_dirs(const std::string& source);

// read one run folder (every problem is a warning in *warnings, never an exception)
RunInfo read_run(const std::string& dir, int64_t until, std::vector<std::string>* warnings);

// the whole summary of the given sources; no runs, or an unknown reference -> util::Error
Summary summarize(const std::vector<std::string>& sources, const SummaryOptions& opt);

// summary.json, summary.md (also returned), curves.svg and curves_tasks.svg into out_dir
std::string write_summary(const Summary& s, const std::string& out_dir);
nlohmann::json summary_json(const Summary& s);
std::string summary_markdown(const Summary& s);

}  // namespace analyse
