// SVG shapes as text.
#include "analyse/svg.h"

#include <algorithm>
#include <cmath>

#include "util/error.h"

namespace analyse {

Svg::Svg(double width, double height) : width_(width), height_(height) {
  rect(0, 0, width, height, "#ffffff");
}

void Svg::rect(double x, double y, double w, double h, const std::string& fill,
               const std::string& stroke) {
  body_ += util::fmt(
      "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"%s\" "
      "stroke=\"%s\"/>\n",
      x, y, w, h, fill.c_str(), stroke.c_str());
}

void Svg::circle(double cx, double cy, double r, const std::string& fill,
                 const std::string& stroke) {
  body_ += util::fmt("<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\" fill=\"%s\" stroke=\"%s\"/>\n", cx,
                     cy, r, fill.c_str(), stroke.c_str());
}

void Svg::line(double x1, double y1, double x2, double y2, const std::string& stroke, double width,
               const std::string& dash) {
  body_ += util::fmt(
      "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"%s\" "
      "stroke-width=\"%.2f\"%s/>\n",
      x1, y1, x2, y2, stroke.c_str(), width,
      dash.empty() ? "" : (" stroke-dasharray=\"" + dash + "\"").c_str());
}

void Svg::polyline(const double* xy, int n, const std::string& stroke, double width) {
  std::string pts;
  for (int i = 0; i < n; ++i)
    pts += util::fmt("%s%.2f,%.2f", i ? " " : "", xy[2 * i], xy[2 * i + 1]);
  body_ +=
      util::fmt("<polyline points=\"%s\" fill=\"none\" stroke=\"%s\" stroke-width=\"%.2f\"/>\n",
                pts.c_str(), stroke.c_str(), width);
}

void Svg::polygon(const double* xy, int n, const std::string& fill, double opacity) {
  std::string pts;
  for (int i = 0; i < n; ++i)
    pts += util::fmt("%s%.2f,%.2f", i ? " " : "", xy[2 * i], xy[2 * i + 1]);
  body_ += util::fmt("<polygon points=\"%s\" fill=\"%s\" fill-opacity=\"%.2f\" stroke=\"none\"/>\n",
                     pts.c_str(), fill.c_str(), opacity);
}

void Svg::text(double x, double y, const std::string& s, double size, const std::string& anchor,
               const std::string& fill, double rotate) {
  const std::string turn =
      rotate != 0 ? util::fmt(" transform=\"rotate(%.1f %.2f %.2f)\"", rotate, x, y) : "";
  body_ += util::fmt(
      "<text x=\"%.2f\" y=\"%.2f\" font-family=\"sans-serif\" font-size=\"%.1f\" "
      "text-anchor=\"%s\" fill=\"%s\"%s>%s</text>\n",
      x, y, size, anchor.c_str(), fill.c_str(), turn.c_str(), xml_escape(s).c_str());
}

std::string Svg::str() const {
  return util::fmt(
             "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
             "viewBox=\"0 0 %.0f %.0f\">\n",
             width_, height_, width_, height_) +
         body_ + "</svg>\n";
}

std::string diverging_colour(double v) {
  v = std::max(-1.0, std::min(1.0, std::isfinite(v) ? v : 0.0));
  // white at 0, towards (33, 102, 172) at -1 and (178, 24, 43) at +1
  const double r0 = v < 0 ? 33 : 178, g0 = v < 0 ? 102 : 24, b0 = v < 0 ? 172 : 43;
  const double a = std::fabs(v);
  auto mix = [&](double c) { return (int)std::lround(255 + (c - 255) * a); };
  return util::fmt("#%02x%02x%02x", mix(r0), mix(g0), mix(b0));
}

std::string category_colour(int i) {
  static const char* const kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                         "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return kColours[((i % 10) + 10) % 10];
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace analyse
