#pragma once
// Progress on stderr for all three programs: on a terminal one line updated in place (at most
// twice a second), otherwise a line every 10 s (a log file or a pipe is not flooded), and the
// final state always.
#include <chrono>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace tumble {

class ProgressLine {
public:
  explicit ProgressLine(bool quiet) : quiet_(quiet), tty_(isatty(2) != 0) {}
  // Whether a line is due now (`final`: the last update, always shown).
  bool due(bool final = false) const {
    if (quiet_) return false;
    if (final) return true;
    return seconds(Clock::now() - last_) >= (tty_ ? 0.5 : 10.0);
  }
  void show(const std::string& text, bool final = false) {
    if (!due(final)) return;
    last_ = Clock::now();
    std::fprintf(stderr, tty_ ? "\r%s   " : "%s\n", text.c_str());
    if (tty_ && final) std::fprintf(stderr, "\n");
    shown_ = true;
    std::fflush(stderr);
  }
  // Ends an updating line that was not closed by a final update.
  void finish() {
    if (tty_ && shown_ && !quiet_) std::fprintf(stderr, "\n");
    shown_ = false;
  }
  double elapsed_s() const { return seconds(Clock::now() - start_); }
  bool terminal() const { return tty_; }

private:
  using Clock = std::chrono::steady_clock;
  static double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
  bool quiet_, tty_;
  bool shown_ = false;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_ = Clock::now() - std::chrono::hours(1); // the first update shows at once
};

} // namespace tumble
