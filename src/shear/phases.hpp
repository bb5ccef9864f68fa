#pragma once
// The phases of one experiment (experiment.cpp runs them in order) and what they share.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/progress.hpp"
#include "dem/shear_scene.hpp"
#include "shear/run_dir.hpp"

namespace shearperm::shear {

struct Experiment {
  dem::ShearScene scene;
  std::vector<std::string> overrides;
  RunDir run;
  std::uint64_t fingerprint = 0;  // run_fingerprint: the checkpoints' identity
  bool resume = false;
  Progress progress;
  std::chrono::steady_clock::time_point start;  // of the command (the wall times)
};

/// Phases 1-2: sparse random grains (sparse.csv, scene.json) compacted without friction to static
/// equilibrium at the target stress, checkpointed (compaction.bin); writes packing.csv and
/// compaction.json, returns the latter's object.
nlohmann::json compact(Experiment& x);

/// Phases 3-4: the platens settle under the vertical servo, then the shear to the final strain
/// with its history rows, snapshots and checkpoints (checkpoint.bin); returns the summary without
/// its band.
nlohmann::json settle_and_shear(Experiment& x, const nlohmann::json& compaction);

/// The scene as run, resolved (defaults, --set, derived rates, the time step `dt`): scene.json,
/// for the cross-checking codes (yade_scripts/) and the record.
nlohmann::json resolved_scene(const dem::ShearScene& sc, const std::vector<std::string>& overrides, double dt);
/// D10 … Sauter diameter as JSON (m, m³; compaction.json "gradation").
nlohmann::json to_json(const GradationSummary& s);

}  // namespace shearperm::shear
