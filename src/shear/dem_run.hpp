#pragma once
// `shearperm dem`: a DEM verification scene (dem::Scene) run for its duration in the time loop,
// observed by the stability check, the energy history, the checkpoint and the progress line.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace shearperm::shear {

struct DemRequest {
  std::filesystem::path scene, run;
  std::vector<std::string> overrides;
  bool resume = false, quiet = false;
};

/// Writes RUN/summary.json (contacts, particles, energy) and RUN/history.csv (energy over time),
/// RUN/checkpoint.bin while running; returns the summary without its contact and particle lists
/// (their counts instead), with "run". Throws InputError for a bad scene or checkpoint,
/// RuntimeError for an unstable step.
nlohmann::json run_dem_scene(const DemRequest& request);

}  // namespace shearperm::shear
