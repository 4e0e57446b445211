// A small SVG writer: shapes and text appended to a document, and a colour scale. Enough for the
// w-space figures (heatmap, scatter, trajectories); no layout engine.
#pragma once
#include <string>

namespace analyse {

class Svg {
 public:
  Svg(double width, double height);
  void rect(double x, double y, double w, double h, const std::string& fill,
            const std::string& stroke = "none");
  void circle(double cx, double cy, double r, const std::string& fill,
              const std::string& stroke = "none");
  void line(double x1, double y1, double x2, double y2, const std::string& stroke, double width = 1,
            const std::string& dash = "");
  // a polyline through n points xy (2n values)
  void polyline(const double* xy, int n, const std::string& stroke, double width = 1.5);
  // a closed polygon through n points xy (2n values), filled with `fill` at `opacity`
  void polygon(const double* xy, int n, const std::string& fill, double opacity = 1);
  // anchor: start | middle | end; rotate: degrees about (x, y)
  void text(double x, double y, const std::string& s, double size = 12,
            const std::string& anchor = "start", const std::string& fill = "#222",
            double rotate = 0);
  // the finished document
  std::string str() const;

 private:
  double width_, height_;
  std::string body_;
};

// "#rrggbb" of a diverging blue-white-red scale at v in [-1, 1] (clamped)
std::string diverging_colour(double v);
// "#rrggbb" of the i-th of a fixed set of distinct colours (cycles)
std::string category_colour(int i);
// text with &, <, > and quotes escaped for XML
std::string xml_escape(const std::string& s);

}  // namespace analyse
