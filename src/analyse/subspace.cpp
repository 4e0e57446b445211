// The policy-subspace sweep's CSV, JSON and figure.
#include "analyse/subspace.h"

#include <algorithm>
#include <cmath>

#include "analyse/svg.h"
#include "util/error.h"

namespace analyse {

namespace {

constexpr double kPi = 3.14159265358979323846;

double degrees(double a) { return a * 180.0 / kPi; }

// the angle of a w in [0, 360) degrees
double angle_deg_of(double x, double y) {
  double d = degrees(std::atan2(y, x));
  return d < 0 ? d + 360.0 : d;
}

// "#rrggbb" from white (0) to a dark green (1), clamped
std::string success_colour(double v) {
  v = std::max(0.0, std::min(1.0, std::isfinite(v) ? v : 0.0));
  auto mix = [&](double c) { return (int)std::lround(255 + (c - 255) * v); };
  return util::fmt("#%02x%02x%02x", mix(0), mix(109), mix(44));
}

// a triangle (outline) of half-size h centred at (x, y)
void triangle(Svg& svg, double x, double y, double h, const std::string& colour, double width) {
  const double xy[8] = {x, y - h, x + h, y + 0.8 * h, x - h, y + 0.8 * h, x, y - h};
  svg.polyline(xy, 4, colour, width);
}

}  // namespace

std::vector<double> circle_angles(int n) {
  std::vector<double> a(std::max(n, 0));
  for (int i = 0; i < n; ++i) a[i] = 2.0 * kPi * i / n;
  return a;
}

std::string subspace_csv(const SubspaceSweep& s) {
  const size_t T = s.tasks.size();
  std::string out = "kind,angle_deg,w0,w1,task,success,return\n";
  for (size_t t = 0; t < T; ++t) {
    const double x = s.learned_w[2 * t], y = s.learned_w[2 * t + 1];
    out += util::fmt("learned,%.4f,%.9g,%.9g,%s,%.6g,%.6g\n", angle_deg_of(x, y), x, y,
                     s.tasks[t].c_str(), s.learned_success[t], s.learned_return[t]);
  }
  for (size_t i = 0; i < s.angle.size(); ++i)
    for (size_t t = 0; t < T; ++t)
      out += util::fmt("sampled,%.4f,%.9g,%.9g,%s,%.6g,%.6g\n", degrees(s.angle[i]),
                       std::cos(s.angle[i]), std::sin(s.angle[i]), s.tasks[t].c_str(),
                       s.success[i * T + t], s.ret[i * T + t]);
  return out;
}

nlohmann::json subspace_json(const SubspaceSweep& s) {
  const size_t T = s.tasks.size();
  nlohmann::json j;
  j["tasks"] = s.tasks;
  j["episodes_per_task"] = s.episodes;
  for (size_t t = 0; t < T; ++t) {
    const double x = s.learned_w[2 * t], y = s.learned_w[2 * t + 1];
    j["learned"][s.tasks[t]] = {{"w", {x, y}},
                                {"angle_deg", angle_deg_of(x, y)},
                                {"success", s.learned_success[t]},
                                {"return", s.learned_return[t]}};
  }
  j["samples"] = nlohmann::json::array();
  for (size_t i = 0; i < s.angle.size(); ++i) {
    nlohmann::json p = {{"angle_deg", degrees(s.angle[i])},
                        {"w", {std::cos(s.angle[i]), std::sin(s.angle[i])}}};
    for (size_t t = 0; t < T; ++t) {
      p["success"][s.tasks[t]] = s.success[i * T + t];
      p["return"][s.tasks[t]] = s.ret[i * T + t];
    }
    j["samples"].push_back(p);
  }
  return j;
}

std::string subspace_svg(const SubspaceSweep& s, const std::string& title) {
  const int T = (int)s.tasks.size(), S = (int)s.angle.size();
  // one column per task: the circle panel, then the return strip
  const double col = 300, R = 100, top = 60, strip_top = top + 2 * R + 84, strip_h = 110;
  const double width = std::max(1, T) * col, height = strip_top + strip_h + 95;
  Svg svg(width, height);
  svg.text(width / 2, 24, title, 16, "middle");
  svg.text(width / 2, 44,
           util::fmt("policies at %d angles on the unit circle, w = (cos a, sin a); %d episodes "
                     "per task and point; triangles: the tasks' learned w",
                     S, s.episodes),
           11, "middle", "#555");
  // the largest return over the sweep scales every strip (returns of one task family)
  double rmax = 0;
  for (double r : s.ret) rmax = std::max(rmax, std::isfinite(r) ? r : 0.0);
  for (double r : s.learned_return) rmax = std::max(rmax, std::isfinite(r) ? r : 0.0);
  if (rmax <= 0) rmax = 1;
  for (int t = 0; t < T; ++t) {
    const double cx = t * col + col / 2, cy = top + 34 + R;
    svg.text(cx, top + 2, s.tasks[t], 13, "middle");
    // the circle and the w axes
    svg.line(cx - R - 14, cy, cx + R + 14, cy, "#cccccc");
    svg.line(cx, cy - R - 14, cx, cy + R + 14, "#cccccc");
    svg.text(cx + R + 16, cy + 4, "w0", 10, "start", "#888");
    svg.text(cx + 3, cy - R - 16, "w1", 10, "start", "#888");
    svg.circle(cx, cy, R, "none", "#999999");
    // the sampled policies, coloured by this task's success rate there
    for (int i = 0; i < S; ++i)
      svg.circle(cx + R * std::cos(s.angle[i]), cy - R * std::sin(s.angle[i]), 6,
                 success_colour(s.success[i * T + t]), "#333333");
    // the learned w of every task (this task's drawn larger), at their direction on the circle
    for (int u = 0; u < T; ++u) {
      const double x = s.learned_w[2 * u], y = s.learned_w[2 * u + 1];
      const double n = std::hypot(x, y);
      if (!(n > 0)) continue;
      const double px = cx + (R + 16) * x / n, py = cy - (R + 16) * y / n;
      triangle(svg, px, py, u == t ? 8 : 5.5, category_colour(u), u == t ? 2.5 : 1.5);
    }
    svg.text(cx, cy + R + 40,
             util::fmt("learned w: success %.2f, return %.0f", s.learned_success[t],
                       s.learned_return[t]),
             10, "middle", "#333");
    // the return along the circle (0 to 360 degrees), the tasks' learned angles dashed
    const double x0 = t * col + 40, x1 = (t + 1) * col - 20, y0 = strip_top,
                 y1 = strip_top + strip_h;
    svg.rect(x0, y0, x1 - x0, y1 - y0, "none", "#bbbbbb");
    std::vector<double> xy;
    for (int i = 0; i < S; ++i) {
      xy.push_back(x0 + (x1 - x0) * degrees(s.angle[i]) / 360.0);
      xy.push_back(y1 - (y1 - y0) * std::max(0.0, s.ret[i * T + t]) / rmax);
    }
    if (S > 0) svg.polyline(xy.data(), S, "#2c6d2c", 1.5);
    for (int u = 0; u < T; ++u) {
      const double x =
          x0 + (x1 - x0) * angle_deg_of(s.learned_w[2 * u], s.learned_w[2 * u + 1]) / 360.0;
      svg.line(x, y0, x, y1, category_colour(u), 1, "3,3");
    }
    svg.text(x0, y1 + 14, "0", 9, "middle", "#666");
    svg.text(x1, y1 + 14, "360", 9, "middle", "#666");
    svg.text((x0 + x1) / 2, y1 + 14, "angle a (degrees)", 9, "middle", "#666");
    svg.text(x0 - 4, y0 + 8, util::fmt("%.0f", rmax), 9, "end", "#666");
    svg.text(x0 - 4, y1, "0", 9, "end", "#666");
    svg.text(x0 - 26, (y0 + y1) / 2, "return", 9, "middle", "#666", -90);
  }
  // the legends: the success scale, the tasks' colours
  const double ly = height - 40;
  svg.text(20, ly - 8, "success rate", 10, "start", "#333");
  for (int i = 0; i <= 10; ++i) {
    svg.rect(20 + i * 14, ly, 14, 10, success_colour(i / 10.0), "#999999");
  }
  svg.text(20, ly + 22, "0", 9, "start", "#666");
  svg.text(20 + 11 * 14, ly + 22, "1", 9, "end", "#666");
  double lx = 220;
  for (int u = 0; u < T; ++u) {
    triangle(svg, lx, ly + 5, 5, category_colour(u), 1.5);
    svg.text(lx + 10, ly + 9, s.tasks[u] + " (learned w)", 10, "start", "#333");
    lx += 30 + 7.0 * (s.tasks[u].size() + 12);
  }
  return svg.str();
}

}  // namespace analyse
