#include "pipeline/campaign_progress.hpp"

#include <algorithm>
#include <cstdio>

namespace shearperm::pipeline {

CampaignProgress::CampaignProgress(bool on) : line_(on), start_(Clock::now()) {}

void CampaignProgress::plan(const std::map<std::string, double>& stage_work) {
  planned_ = stage_work;
  total_ = 0;
  for (const auto& [name, work] : stage_work) total_ += work;
  start_ = Clock::now();
}

void CampaignProgress::begin_stage(const std::string& stage, std::size_t jobs) {
  stage_ = stage, jobs_ = jobs, jobs_done_ = 0;
  print(false);
}

void CampaignProgress::job_done(double work) {
  ++jobs_done_;
  done_ += work, computed_ += work, counted_[stage_] += work;
  print(false);
}

void CampaignProgress::reused(double work) { done_ += work, counted_[stage_] += work; }

void CampaignProgress::end_stage(const std::string& stage, bool computed) {
  const auto p = planned_.find(stage);
  if (p == planned_.end()) return;  // not in the plan (the shear and the band)
  const double rest = std::max(0.0, p->second - counted_[stage]);
  done_ += rest, counted_[stage] += rest;
  if (computed) computed_ += rest;
  if (stage_ != stage) jobs_ = jobs_done_ = 0;  // a stage without jobs
  stage_ = stage;
  print(computed);
}

double CampaignProgress::fraction_done() const { return total_ > 0 ? std::min(1.0, done_ / total_) : 0.0; }

void CampaignProgress::print(bool force) {
  if (!line_.on() || total_ <= 0) return;
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  const double rate = elapsed > 0 ? computed_ / elapsed : 0.0;  // estimated work per wall second
  const double left = std::max(0.0, total_ - done_);
  const double f = fraction_done();
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(f * kWidth + 0.5);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  char eta[32] = "ETA --";
  if (rate > 0) std::snprintf(eta, sizeof eta, "ETA %.0f s", left / rate);
  char jobs[48] = "";
  if (jobs_ > 0) std::snprintf(jobs, sizeof jobs, " %zu/%zu", jobs_done_, jobs_);
  char line[256];
  std::snprintf(line, sizeof line, "reproduce [%s] %3.0f%%  %s%s  %.0f s  %s", bar.c_str(), 100.0 * f, stage_.c_str(), jobs, elapsed, eta);
  line_.show(line, force);
  if (left <= 0) line_.done();
}

}  // namespace shearperm::pipeline
