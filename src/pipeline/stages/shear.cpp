// The shear stage: the simple shear test of the scene into OUT/shear/ (src/shear), continued from
// its checkpoint when the same run was interrupted; a finished `shearperm shear` run of this very
// scene and code placed in OUT/shear/ is adopted instead of rerun.
#include <fmt/format.h>

#include "pipeline/stages/common.hpp"

namespace shearperm::pipeline {

namespace fs = std::filesystem;

namespace {

/// True when RUN/summary.json was written by a run of this scene text under this shear code.
bool is_this_run(const Context& c, const StageBasis& basis) {
  if (!fs::exists(c.run / "band.json") || !fs::exists(c.run / "summary.json")) return false;
  const nlohmann::json summary = read_json(c.run / "summary.json");
  if (summary.value("scene_fingerprint", "") != fingerprint_of(basis.parameters.at("scene"))) return false;
  if (!summary.contains("code") || !summary["code"].is_object()) return false;  // a run of an older shearperm: its code is not known
  for (const auto& [unit, hash] : basis.code)
    if (unit.rfind("stages/", 0) != 0 && summary["code"].value(unit, "") != hash) return false;
  return true;
}

}  // namespace

Stage shear_stage() {
  StageDecl d{"shear", {}, {"scene"}, {"core", "dem", "micro", "shear", "particles_io", "stages/shear"}, {"shear/summary.json", "shear/band.json"}};
  return {d, [](Context& c) {
            // a checkpoint of this very run is continued; one of another scene or code is not
            const bool same_run = c.stopped_before;
            std::error_code ec;
            if (!same_run) fs::remove(c.run / "checkpoint.bin", ec);
            c.request.run_shear(c.run, same_run && fs::exists(c.run / "checkpoint.bin"));
            return JobCounts{1, 0};
          }};
}

bool adoptable_shear_run(const Context& c, const StageBasis& basis) { return !c.ledger.up_to_date("shear", c.fingerprint.at("shear")) && is_this_run(c, basis); }

}  // namespace shearperm::pipeline
