// w CSVs and SVG figures of a run's task vectors.
#include "analyse/w_space.h"

#include <algorithm>
#include <cmath>

#include "analyse/svg.h"
#include "util/error.h"
#include "util/fs.h"

namespace analyse {

bool add_snapshot(const nlohmann::json& record, const std::string& origin, WSpace* ws,
                  int (*rank)(const std::string&)) {
  if (!record.is_object() || !record.contains("task_vectors")) return false;
  const nlohmann::json& tv = record["task_vectors"];
  try {
    const int K = tv.at("K").get<int>();
    const nlohmann::json& w = tv.at("w");
    // the tasks in the record's order, else the w object's keys (ranked when a rank is given)
    std::vector<std::string> tasks;
    if (tv.contains("tasks")) {
      tasks = tv["tasks"].get<std::vector<std::string>>();
    } else {
      for (auto it = w.begin(); it != w.end(); ++it) tasks.push_back(it.key());
      if (rank)
        std::stable_sort(
            tasks.begin(), tasks.end(),
            [&](const std::string& a, const std::string& b) { return rank(a) < rank(b); });
    }
    if (K <= 0 || tasks.empty())
      util::fail("%s: task_vectors has no tasks or K = %d", origin.c_str(), K);
    if (ws->history.empty()) {
      ws->tasks = tasks;
      ws->K = K;
    } else if (tasks != ws->tasks || K != ws->K) {
      util::fail("%s: task_vectors of other tasks or another K than the earlier records",
                 origin.c_str());
    }
    WSnapshot s;
    s.env_steps = record.value("env_steps", (int64_t)-1);
    for (const std::string& t : tasks) {
      const nlohmann::json& row = w.at(t);
      if ((int)row.size() != K)
        util::fail("%s: w of '%s' has %zu values, K = %d", origin.c_str(), t.c_str(), row.size(),
                   K);
      for (auto& v : row) s.w.push_back(v.get<double>());
    }
    ws->history.push_back(std::move(s));
  } catch (const nlohmann::json::exception& e) {
    util::fail("%s: task_vectors is malformed (%s)", origin.c_str(), e.what());
  }
  return true;
}

namespace {

// the plot area of a scatter: data range -> pixels, with a margin and equal scales on both axes
struct Frame {
  double x0, y0, size;  // pixel origin (top-left) and side of the square area
  double lo[2], span;   // data minimum per axis and the common span
  double px(double x) const { return x0 + (x - lo[0]) / span * size; }
  double py(double y) const { return y0 + size - (y - lo[1]) / span * size; }
};

Frame frame_of(const std::vector<double>& xy, double x0, double y0, double size) {
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (size_t i = 0; i + 1 < xy.size(); i += 2)
    for (int a = 0; a < 2; ++a) {
      lo[a] = std::min(lo[a], xy[i + a]);
      hi[a] = std::max(hi[a], xy[i + a]);
    }
  double span = std::max(hi[0] - lo[0], hi[1] - lo[1]);
  if (!(span > 0)) span = 1;
  span *= 1.2;  // 10 % margin on each side
  Frame f{x0, y0, size, {0, 0}, span};
  for (int a = 0; a < 2; ++a) f.lo[a] = 0.5 * (lo[a] + hi[a]) - 0.5 * span;
  return f;
}

// axes through the data origin (0, 0) when it is in view, and the frame
void draw_axes(Svg& svg, const Frame& f, const std::string& xlabel, const std::string& ylabel) {
  svg.rect(f.x0, f.y0, f.size, f.size, "none", "#999");
  if (f.lo[0] < 0 && f.lo[0] + f.span > 0)
    svg.line(f.px(0), f.y0, f.px(0), f.y0 + f.size, "#ccc", 1, "4,3");
  if (f.lo[1] < 0 && f.lo[1] + f.span > 0)
    svg.line(f.x0, f.py(0), f.x0 + f.size, f.py(0), "#ccc", 1, "4,3");
  svg.text(f.x0 + f.size / 2, f.y0 + f.size + 30, xlabel, 13, "middle");
  svg.text(f.x0 - 20, f.y0 + f.size / 2, ylabel, 13, "middle", "#222", -90);
  // the range of each axis at its ends
  svg.text(f.x0, f.y0 + f.size + 14, util::fmt("%.2f", f.lo[0]), 10, "start", "#666");
  svg.text(f.x0 + f.size, f.y0 + f.size + 14, util::fmt("%.2f", f.lo[0] + f.span), 10, "end",
           "#666");
  svg.text(f.x0 - 4, f.y0 + f.size, util::fmt("%.2f", f.lo[1]), 10, "end", "#666");
  svg.text(f.x0 - 4, f.y0 + 10, util::fmt("%.2f", f.lo[1] + f.span), 10, "end", "#666");
}

std::string axis_label(const Pca& p, int d) {
  return util::fmt("PC%d (%.1f %% of the variance)", d + 1,
                   d < (int)p.explained.size() ? 100 * p.explained[d] : 0.0);
}

}  // namespace

std::string cosine_svg(const std::vector<std::string>& tasks, const std::vector<double>& cosine,
                       const std::string& title) {
  const int T = (int)tasks.size();
  const double cell = 44, left = 170, top = 60;
  Svg svg(left + T * cell + 120, top + T * cell + 150);
  svg.text(left, 28, title + ": cosine similarity of the tasks' w", 15);
  for (int a = 0; a < T; ++a) {
    svg.text(left - 8, top + a * cell + cell / 2 + 4, tasks[a], 12, "end");
    svg.text(left + a * cell + cell / 2, top + T * cell + 10, tasks[a], 12, "end", "#222", -60);
    for (int b = 0; b < T; ++b) {
      const double c = cosine[(size_t)a * T + b];
      svg.rect(left + b * cell, top + a * cell, cell, cell, diverging_colour(c), "#fff");
      svg.text(left + b * cell + cell / 2, top + a * cell + cell / 2 + 4, util::fmt("%.2f", c), 11,
               "middle", std::fabs(c) > 0.6 ? "#fff" : "#222");
    }
  }
  // the colour scale
  const double sx = left + T * cell + 30;
  for (int i = 0; i <= 20; ++i)
    svg.rect(sx, top + i * (T * cell / 21.0), 18, T * cell / 21.0 + 0.5,
             diverging_colour(1.0 - i / 10.0));
  svg.text(sx + 24, top + 10, "+1", 11);
  svg.text(sx + 24, top + T * cell / 2 + 4, "0", 11);
  svg.text(sx + 24, top + T * cell, "-1", 11);
  return svg.str();
}

std::string pca_svg(const std::vector<std::string>& tasks, const Pca& p, const std::string& title) {
  const double left = 80, top = 50, size = 480;
  Svg svg(left + size + 200, top + size + 60);
  svg.text(left, 30, title + ": the tasks' w on their first two principal components", 15);
  std::vector<double> xy;
  for (int t = 0; t < p.rows; ++t) {
    xy.push_back(p.coords[(size_t)t * p.dims]);
    xy.push_back(p.dims > 1 ? p.coords[(size_t)t * p.dims + 1] : 0.0);
  }
  const Frame f = frame_of(xy, left, top, size);
  draw_axes(svg, f, axis_label(p, 0), p.dims > 1 ? axis_label(p, 1) : "(K = 1: one component)");
  // labels right of their dots, pushed down below any earlier label they would overlap
  std::vector<std::pair<double, double>> placed;  // (x, y) of the labels drawn so far
  for (int t = 0; t < p.rows; ++t) {
    const double x = f.px(xy[2 * t]), y = f.py(xy[2 * t + 1]);
    svg.circle(x, y, 6, category_colour(t), "#333");
    double ly = y + 4;
    // each pass moves the label below one it overlaps, so T passes are enough
    bool moved = true;
    for (size_t pass = 0; moved && pass <= placed.size(); ++pass) {
      moved = false;
      for (const auto& q : placed)
        if (std::fabs(q.first - (x + 9)) < 110 && std::fabs(q.second - ly) < 13) {
          ly = q.second + 13;
          moved = true;
        }
    }
    if (ly != y + 4) svg.line(x + 4, y + 2, x + 9, ly - 4, "#999", 0.8);
    svg.text(x + 9, ly, tasks[t], 12);
    placed.push_back({x + 9, ly});
  }
  return svg.str();
}

std::string pca_history_svg(const WSpace& ws, const Pca& final_pca, const std::string& title) {
  const int T = (int)ws.tasks.size(), S = (int)ws.history.size();
  const double left = 80, top = 50, size = 480;
  Svg svg(left + size + 200, top + size + 60);
  svg.text(left, 30,
           util::fmt("%s: w over %d evaluations (final w's components)", title.c_str(), S), 15);
  // every snapshot in the final basis: xy[t][s]
  std::vector<std::vector<double>> xy(T);
  std::vector<double> all;
  for (int s = 0; s < S; ++s) {
    const std::vector<double> c = project(final_pca, ws.history[s].w, T);
    for (int t = 0; t < T; ++t) {
      const double x = c[(size_t)t * final_pca.dims];
      const double y = final_pca.dims > 1 ? c[(size_t)t * final_pca.dims + 1] : 0.0;
      xy[t].push_back(x);
      xy[t].push_back(y);
      all.push_back(x);
      all.push_back(y);
    }
  }
  const Frame f = frame_of(all, left, top, size);
  draw_axes(svg, f, axis_label(final_pca, 0),
            final_pca.dims > 1 ? axis_label(final_pca, 1) : "(K = 1: one component)");
  for (int t = 0; t < T; ++t) {
    std::vector<double> px;
    for (int s = 0; s < S; ++s) {
      px.push_back(f.px(xy[t][2 * s]));
      px.push_back(f.py(xy[t][2 * s + 1]));
    }
    const std::string col = category_colour(t);
    svg.polyline(px.data(), S, col, 1.5);
    // the first evaluation hollow, the last filled and labelled
    svg.circle(px[0], px[1], 4, "#fff", col);
    svg.circle(px[2 * S - 2], px[2 * S - 1], 6, col, "#333");
    svg.text(px[2 * S - 2] + 9, px[2 * S - 1] + 4, ws.tasks[t], 12);
  }
  if (S > 0)
    svg.text(
        left, top + size + 50,
        util::fmt("hollow: env step %lld; filled: env step %lld",
                  (long long)ws.history.front().env_steps, (long long)ws.history.back().env_steps),
        11, "start", "#666");
  return svg.str();
}

std::vector<std::string> write_w_space(const WSpace& ws, const std::string& out_dir,
                                       const std::string& title) {
  if (ws.history.empty()) util::fail("analyse: no task vectors to analyse (a method without w?)");
  const int T = (int)ws.tasks.size(), K = ws.K;
  const WSnapshot& last = ws.history.back();
  const Pca p = pca(last.w, T, K, 2);
  util::make_dirs(out_dir);
  std::vector<std::string> written;
  auto put = [&](const std::string& name, const std::string& text) {
    const std::string path = out_dir + "/" + name;
    util::write_file_atomic(path, text.data(), text.size());
    written.push_back(path);
  };
  // w.csv: the final w with its PCA coordinates
  std::string csv = "task";
  for (int k = 0; k < K; ++k) csv += util::fmt(",w%d", k);
  csv += ",pc1,pc2\n";
  for (int t = 0; t < T; ++t) {
    csv += ws.tasks[t];
    for (int k = 0; k < K; ++k) csv += util::fmt(",%.9g", last.w[(size_t)t * K + k]);
    csv += util::fmt(",%.9g,%.9g\n", p.coords[(size_t)t * p.dims],
                     p.dims > 1 ? p.coords[(size_t)t * p.dims + 1] : 0.0);
  }
  put("w.csv", csv);
  // w_history.csv: every snapshot, projected onto the final components
  std::string hist = "env_steps,task";
  for (int k = 0; k < K; ++k) hist += util::fmt(",w%d", k);
  hist += ",pc1,pc2\n";
  for (const WSnapshot& s : ws.history) {
    const std::vector<double> c = project(p, s.w, T);
    for (int t = 0; t < T; ++t) {
      hist += util::fmt("%lld,%s", (long long)s.env_steps, ws.tasks[t].c_str());
      for (int k = 0; k < K; ++k) hist += util::fmt(",%.9g", s.w[(size_t)t * K + k]);
      hist += util::fmt(",%.9g,%.9g\n", c[(size_t)t * p.dims],
                        p.dims > 1 ? c[(size_t)t * p.dims + 1] : 0.0);
    }
  }
  put("w_history.csv", hist);
  put("cosine.svg", cosine_svg(ws.tasks, cosine_matrix(last.w, T, K), title));
  put("pca.svg", pca_svg(ws.tasks, p, title));
  put("pca_history.svg", pca_history_svg(ws, p, title));
  return written;
}

}  // namespace analyse
