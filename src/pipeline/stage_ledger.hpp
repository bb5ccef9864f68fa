#pragma once
// The campaign's cache: each stage's fingerprint and what it was made of (its inputs'
// fingerprints, parameters and code hashes: stage_graph.hpp) in OUT/stages.json beside the graph,
// and each job's result in OUT/jobs/STAGE/KEY.json beside the fingerprint it was computed under. A
// stage whose fingerprint is unchanged and whose outputs exist is skipped; a job computed under
// the stage's current fingerprint is reused, so a killed stage resumes where it was.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/stage_graph.hpp"

namespace shearperm::pipeline {

/// FNV-1a of the text, as 16 hex digits.
std::string fingerprint_of(const std::string& text);

class StageLedger {
public:
  /// The layout of stages.json this code writes (1: before the stage graph, no "layout" key).
  static constexpr int kLayout = 2;

  /// Reads OUT/stages.json when it exists (an unreadable one is ignored: every stage reruns).
  /// Throws InputError for one of an older layout, naming what to do.
  StageLedger(std::filesystem::path out, nlohmann::json graph);

  /// True when `stage` last finished under `fingerprint`.
  bool up_to_date(const std::string& stage, const std::string& fingerprint) const;
  /// Records a stage's outcome (ran or skipped, wall time, jobs run and reused) and rewrites
  /// stages.json atomically; skipping a stage already done under `fingerprint` keeps the wall
  /// time and job counts of the run that made it.
  /// `why`: the reasons it ran (dry_run_reasons), kept beside it; `jobs_by_rank`: over MPI ranks,
  /// the jobs each ran (kept as "jobs_by_rank" when given).
  void record(const std::string& stage, const std::string& fingerprint, const StageBasis& basis, bool ran, double wall_s, long jobs_run = 0,
              long jobs_reused = 0, const std::vector<std::string>& why = {}, const std::vector<long>& jobs_by_rank = {});
  /// What `stage`'s recorded fingerprint was made of (empty when none is recorded).
  StageBasis recorded_basis(const std::string& stage) const;
  /// True when `stage` is recorded at all, done or not.
  bool recorded(const std::string& stage) const { return stages_.contains(stage); }
  /// Forgets a stage (before it reruns), so that a kill mid-stage never leaves it marked done.
  void invalidate(const std::string& stage);
  /// Records that `stage` starts under `fingerprint`, not done: a kill leaves it marked so, and the
  /// rerun knows it was this very stage's work that stopped (the shear continues its checkpoint).
  void begin(const std::string& stage, const std::string& fingerprint, const StageBasis& basis);

  /// The cached result of `key` in `stage` when it was computed under `fingerprint`.
  std::optional<nlohmann::json> job(const std::string& stage, const std::string& key, const std::string& fingerprint) const;
  /// Stores a job's result atomically (safe to call from several threads for different keys).
  void store_job(const std::string& stage, const std::string& key, const std::string& fingerprint, const nlohmann::json& result) const;

  const nlohmann::json& stages() const { return stages_; }

private:
  void write() const;
  std::filesystem::path out_;
  nlohmann::json graph_;
  nlohmann::json stages_ = nlohmann::json::object();
};

}  // namespace shearperm::pipeline
