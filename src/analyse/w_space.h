// The w-space figures (the paper's Fig. 4 and its appendix tables): the tasks' learned vectors w
// as CSV, their cosine-similarity heatmap, the 2-D PCA scatter of the final w, and how w moved
// over a run's evaluations (every snapshot projected onto the final w's two components).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analyse/pca.h"

namespace analyse {

// the tasks' w at one point of a run
struct WSnapshot {
  int64_t env_steps = -1;  // -1: unknown
  std::vector<double> w;   // (T, K) row per task
};

// a run's w over time (history in order; the last one is the final w)
struct WSpace {
  std::vector<std::string> tasks;  // (T)
  int K = 0;
  std::vector<WSnapshot> history;
};

// add the "task_vectors" of a record (an eval.jsonl line or an eval JSON) to ws; false when the
// record has none (a method without w); a record whose tasks or K differ from earlier ones is a
// one-line util::Error naming `origin`. The tasks keep the record's order (task_vectors.tasks);
// records written before it had one are ordered by `rank` (lower first) when given
bool add_snapshot(const nlohmann::json& record, const std::string& origin, WSpace* ws,
                  int (*rank)(const std::string&) = nullptr);

// the files written into out_dir (created): w.csv, w_history.csv, cosine.svg, pca.svg,
// pca_history.svg; returns their paths. `title` heads the figures (e.g. the run's name).
std::vector<std::string> write_w_space(const WSpace& ws, const std::string& out_dir,
                                       const std::string& title);

// the single figures (exposed for tests)
std::string cosine_svg(const std::vector<std::string>& tasks, const std::vector<double>& cosine,
                       const std::string& title);
std::string pca_svg(const std::vector<std::string>& tasks, const Pca& p, const std::string& title);
std::string pca_history_svg(const WSpace& ws, const Pca& final_pca, const std::string& title);

}  // namespace analyse
