#pragma once
// Wall time of a phase, for the stage and job timings every command reports.
#include <chrono>

namespace shearperm {

/// Seconds since `start` (steady clock).
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace shearperm
