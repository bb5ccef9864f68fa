#pragma once
// One progress line on stderr for every long-running command (shear, dem, reproduce): rewritten in
// place on a terminal; otherwise (a log file, a batch job) one line at most every 30 s, so that a
// run in the background still shows where it is without flooding its log. Off: prints nothing.
#include <chrono>
#include <string>

namespace shearperm {

class Progress {
public:
  /// `on` false (--quiet) silences it; whether stderr is a terminal is asked once here.
  explicit Progress(bool on);
  /// Shows `line`: at once on a terminal; else only 30 s after the last line, or when `force`.
  void show(const std::string& line, bool force = false);
  void operator()(const std::string& line) { show(line); }
  /// Ends a line rewritten in place (a newline on a terminal after a shown line); call before
  /// anything else is printed.
  void done();
  bool on() const { return on_; }
  bool tty() const { return tty_; }

private:
  using Clock = std::chrono::steady_clock;
  bool on_, tty_, pending_ = false;
  Clock::time_point last_{};
};

}  // namespace shearperm
