#pragma once
// One overall progress bar for a campaign (after the shear, which shows its own): every stage's
// work is estimated up front in seconds of one core (plan), finished jobs add theirs, reused and
// skipped work counts as done at once; the ETA is the remaining work over the rate of the work
// this run computed itself, so a resumed campaign's bar starts where the last one stopped and its
// ETA is not flattered by the reuse. Printed through core/progress.hpp: on a terminal the line is
// redrawn; otherwise a line at most every 30 s and at each computed stage's end.
#include <chrono>
#include <cstddef>
#include <map>
#include <string>

#include "core/progress.hpp"

namespace shearperm::pipeline {

class CampaignProgress {
public:
  explicit CampaignProgress(bool on);

  /// The estimated work of each stage still to come (seconds of one core; any consistent unit).
  void plan(const std::map<std::string, double>& stage_work);
  /// A stage starts `jobs` computed jobs.
  void begin_stage(const std::string& stage, std::size_t jobs);
  /// One computed job of the current stage, of estimated `work`, has finished.
  void job_done(double work);
  /// Work of the current stage taken from the cache (or the whole stage skipped).
  void reused(double work);
  /// The stage has ended: its work not yet counted is counted now (as computed when `computed`).
  void end_stage(const std::string& stage, bool computed);

  double fraction_done() const;

private:
  using Clock = std::chrono::steady_clock;
  void print(bool force);

  Progress line_;
  std::map<std::string, double> planned_, counted_;
  double total_ = 0, done_ = 0, computed_ = 0;
  std::string stage_;
  std::size_t jobs_ = 0, jobs_done_ = 0;
  Clock::time_point start_;
};

}  // namespace shearperm::pipeline
