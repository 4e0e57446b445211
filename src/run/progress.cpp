// Progress display.
#include "run/progress.h"

#include <unistd.h>

#include <chrono>

#include "util/error.h"
#include "util/clock.h"

namespace app {

Progress::Progress(std::FILE* out, double plain_every_s)
    : out_(out), tty_(isatty(fileno(out)) == 1), every_(plain_every_s) {}

// 1234567 -> "1.23M", 12345 -> "12.3k"
static std::string short_count(double v) {
  if (v >= 1e6) return util::fmt("%.2fM", v / 1e6);
  if (v >= 1e4) return util::fmt("%.1fk", v / 1e3);
  return util::fmt("%.0f", v);
}

static std::string duration_text(double s) {
  if (!(s >= 0) || s > 1e8) return "?";
  long t = (long)s;
  if (t >= 3600) return util::fmt("%ldh%02ldm", t / 3600, (t / 60) % 60);
  if (t >= 60) return util::fmt("%ldm%02lds", t / 60, t % 60);
  return util::fmt("%lds", t);
}

std::string Progress::format(const ProgressState& s) {
  double eta = s.env_steps_per_s > 0 ? (s.total - s.env_steps) / s.env_steps_per_s : -1;
  std::string succ = s.mean_success < 0 ? "-" : util::fmt("%.1f%%", 100 * s.mean_success);
  return util::fmt("%s/%s env steps | %.0f env-steps/s | %.1f updates/s | ETA %s | success %s",
                   short_count((double)s.env_steps).c_str(), short_count((double)s.total).c_str(),
                   s.env_steps_per_s, s.updates_per_s, duration_text(eta).c_str(), succ.c_str());
}

void Progress::update(const ProgressState& s, bool force) {
  double t = util::now_seconds();
  if (tty_) {
    // redraw at most 5 times a second
    if (!force && t - last_ < 0.2) return;
    std::fprintf(out_, "\r%s\033[K", format(s).c_str());
    line_open_ = true;
  } else {
    if (!force && t - last_ < every_) return;
    std::fprintf(out_, "%s\n", format(s).c_str());
  }
  std::fflush(out_);
  last_ = t;
}

void Progress::message(const std::string& line) {
  if (tty_ && line_open_) std::fprintf(out_, "\r\033[K");
  std::fprintf(out_, "%s\n", line.c_str());
  std::fflush(out_);
  line_open_ = false;
  last_ = -1e30;  // redraw the status line right away
}

void Progress::finish() {
  if (tty_ && line_open_) std::fprintf(out_, "\n");
  line_open_ = false;
  std::fflush(out_);
}

}  // namespace app
