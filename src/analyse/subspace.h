// The policy-subspace figure of the paper's §5.4 (its Fig. 3a): for a K = 2 PaCo model, policies
// at evenly spaced angles a on the unit circle (w = (cos a, sin a)) evaluated on each task, and
// the tasks' learned w. One panel per task: the circle with the sampled points coloured by that
// task's success rate at each w and the learned w of every task as triangles; under it the
// task's mean return along the circle. The sweep's numbers as CSV and JSON.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace analyse {

struct SubspaceSweep {
  std::vector<std::string> tasks;                       // (T)
  int episodes = 0;                                     // evaluation episodes per task and point
  std::vector<double> learned_w;                        // (T, 2) the tasks' w as the nets read them
  std::vector<double> learned_success, learned_return;  // (T) each task with its own w
  std::vector<double> angle;                            // (S) radians in [0, 2 pi)
  std::vector<double> success;  // (S, T) success rate of task t with w at angle s
  std::vector<double> ret;      // (S, T) mean episode return of task t there
};

// n evenly spaced angles from 0: 2 pi i / n
std::vector<double> circle_angles(int n);

// "kind,angle_deg,w0,w1,task,success,return": the learned rows (kind learned, each task with its
// own w) then the sampled ones (kind sampled), angle by angle, task by task
std::string subspace_csv(const SubspaceSweep& s);
// {"tasks", "episodes_per_task", "learned": {task: {w, angle_deg, success, return}},
//  "samples": [{angle_deg, w, success: {task: v}, return: {task: v}}]}
nlohmann::json subspace_json(const SubspaceSweep& s);
// the figure (SVG text); `title` heads it
std::string subspace_svg(const SubspaceSweep& s, const std::string& title);

}  // namespace analyse
