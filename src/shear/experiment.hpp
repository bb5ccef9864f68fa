#pragma once
// The paper's simple shear experiment (Sect. 2.1.2, 3.1) as a library: compact -> settle -> shear ->
// analyse, each phase writing its files into a run directory (RunDir), the long ones checkpointed
// so that --resume continues bit for bit. `shearperm shear` and the campaign's shear stage call
// run_experiment; `shearperm micro` calls analyse_run.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "shear/run_dir.hpp"

namespace shearperm::shear {

struct ExperimentRequest {
  std::filesystem::path scene;         // SCENE.toml
  std::vector<std::string> overrides;  // --set section.key=value
  std::filesystem::path run;           // the run directory
  bool resume = false;                 // continue from the compaction's or the shear's checkpoint, or a finished compaction
  bool quiet = false;                  // no progress lines
  bool compaction_only = false;        // stop after the compaction
};

/// Runs the experiment; returns summary.json's object (compaction.json's with compaction_only),
/// with "run" added. Throws InputError for a bad scene or a run directory it cannot continue,
/// RuntimeError for a compaction or settling that fails, or an unstable step.
nlohmann::json run_experiment(const ExperimentRequest& request);

/// The code units (core/code_version.hpp) a run's results depend on: summary.json records their
/// hashes ("code"), and the campaign's shear stage declares them, so that a run made by other code
/// is never adopted as this code's.
const std::vector<std::string>& code_units();
/// {unit: hash} of code_units() in this binary.
nlohmann::json code_hashes();

/// The micro stage's strain window and discretisation (`shearperm micro`).
struct MicroOptions {
  double from = 0.10, to = 0.12;  // snapshot strains of the increment (the paper's Fig. 8); else the last two
  double slab = 0;                // m, 0: D50
  double cell = 0;                // m, 0: 4 D50
  int bins = 18;
};

/// The micro stage on a run's snapshots: profiles.csv, fabric.csv, band.json; returns band.json's
/// object. Throws InputError when the run has too few snapshots.
nlohmann::json analyse_run(const RunDir& run, const MicroOptions& options);

}  // namespace shearperm::shear
