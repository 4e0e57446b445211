// Progress display: a `\r` status line on a terminal, plain periodic lines otherwise.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>

namespace app {

// what the status line shows
struct ProgressState {
  int64_t env_steps = 0, total = 0;
  int64_t updates = 0;
  double env_steps_per_s = 0, updates_per_s = 0;
  double mean_success = -1;  // last evaluation's mean success (-1: none yet)
};

class Progress {
 public:
  // tty: redraw one line; otherwise print a plain line every `plain_every_s` seconds
  explicit Progress(std::FILE* out = stdout, double plain_every_s = 30.0);
  void update(const ProgressState& s, bool force = false);
  // print a message on its own line without breaking the status line
  void message(const std::string& line);
  void finish();
  // the status text (without \r), e.g. "1.20M/20.00M env steps | 260 env-steps/s | ..."
  static std::string format(const ProgressState& s);
  bool is_tty() const { return tty_; }

 private:
  std::FILE* out_;
  bool tty_;
  double every_;
  double last_ = -1e30;
  bool line_open_ = false;
};

}  // namespace app
