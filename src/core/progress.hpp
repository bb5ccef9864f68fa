#pragma once
// A progress bar on stderr for long work: drawn only when stderr is a terminal and not --quiet.
#include <chrono>
#include <cstddef>
#include <string>

namespace shearperm {

class Progress {
public:
  Progress(std::string label, std::size_t total, bool enabled);
  ~Progress();
  void update(std::size_t done);  // cheap when nothing needs redrawing
  void finish();

  /// True when stderr is a terminal: the default for `enabled` unless --quiet.
  static bool stderr_is_tty();

private:
  std::string label_;
  std::size_t total_;
  bool enabled_;
  bool finished_ = false;
  int last_percent_ = -1;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace shearperm
