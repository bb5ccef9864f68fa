// run_experiment: the experiment as the list of its phases (compact -> settle and shear -> analyse),
// each continuing from what the run directory holds when resuming.
#include "shear/experiment.hpp"

#include <omp.h>

#include <fstream>

#include "core/atomic_file.hpp"
#include "core/code_version.hpp"
#include "core/error.hpp"
#include "shear/checkpoint.hpp"
#include "shear/phases.hpp"

namespace shearperm::shear {
namespace {

namespace fs = std::filesystem;

nlohmann::json read_compaction_record(const RunDir& run) {
  std::ifstream in(run.compaction());
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_object()) throw InputError(run.compaction().string(), 0, "unreadable", "delete the run directory to start afresh");
  return j;
}

/// Resuming after the compaction: a shear checkpoint, or (a run stopped after its compaction, or
/// --compaction-only) packing.csv with compaction.json, which an uninterrupted run shears too.
bool compacted(const ExperimentRequest& r, const RunDir& run) {
  if (!r.resume || r.compaction_only) return false;
  if (fs::exists(run.checkpoint()) && !fs::exists(run.packing()))
    throw InputError(run.checkpoint().string(), 0, "a shear checkpoint without the packing.csv it started from", "delete the run directory to start afresh");
  return fs::exists(run.checkpoint()) || (fs::exists(run.compaction()) && fs::exists(run.packing()));
}

/// The band of the finished shear; too small an assembly or too little strain leaves the shear's
/// results standing, with the reason.
nlohmann::json band_of(const RunDir& run) {
  try {
    return analyse_run(run, MicroOptions{});
  } catch (const std::exception& e) {
    return {{"error", e.what()}};
  }
}

}  // namespace

nlohmann::json run_experiment(const ExperimentRequest& r) {
  Experiment x{dem::load_shear_scene(r.scene, r.overrides), r.overrides, RunDir(r.run), run_fingerprint(r.scene, r.overrides, omp_get_max_threads()),
               r.resume, Progress(!r.quiet), std::chrono::steady_clock::now()};
  x.run.create();
  nlohmann::json compaction;
  if (compacted(r, x.run)) {
    compaction = read_compaction_record(x.run);
  } else {
    try {
      compaction = compact(x);
    } catch (const std::invalid_argument& e) {
      throw InputError(x.scene.source, 0, e.what());
    }
    if (r.compaction_only) {
      compaction["run"] = x.run.root().string();
      return compaction;
    }
  }
  nlohmann::json summary = settle_and_shear(x, compaction);
  summary["band"] = band_of(x.run);
  write_file_atomic(x.run.summary(), [&](std::ostream& os) { os << summary.dump(1) << "\n"; });
  std::error_code ec;
  fs::remove(x.run.checkpoint(), ec);
  summary["run"] = x.run.root().string();
  return summary;
}

const std::vector<std::string>& code_units() {
  // the DEM and its contact laws, the homogenisation (the band and Eq. 3), this module, and the
  // particle files it writes and reads back (voxel/particles_io); not the voxelizers
  static const std::vector<std::string> units = {"core", "dem", "micro", "shear", "particles_io"};
  return units;
}

nlohmann::json code_hashes() {
  nlohmann::json code = nlohmann::json::object();
  for (const std::string& unit : code_units()) code[unit] = unit_hash(source_hashes(), unit);
  return code;
}

}  // namespace shearperm::shear
