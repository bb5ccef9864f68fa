#include "core/progress.hpp"

#include <cstdio>

#include <unistd.h>

namespace shearperm {

Progress::Progress(bool on) : on_(on), tty_(::isatty(STDERR_FILENO) == 1) {}

void Progress::show(const std::string& line, bool force) {
  if (!on_) return;
  if (tty_) {
    std::fprintf(stderr, "\r%s   ", line.c_str());
    pending_ = true;
  } else {
    const auto now = Clock::now();
    if (!force && last_ != Clock::time_point{} && now - last_ < std::chrono::seconds(30)) return;
    last_ = now;
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::fflush(stderr);
}

void Progress::done() {
  if (on_ && tty_ && pending_) std::fputc('\n', stderr), std::fflush(stderr);
  pending_ = false;
}

}  // namespace shearperm
