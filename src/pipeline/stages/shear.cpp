// The shear stage: the simple shear test of the scene into OUT/shear/ (src/shear), continued from
// its checkpoint when the same run was interrupted; a finished `shearperm shear` run of this very
// scene and code placed in OUT/shear/ is adopted instead of rerun.
#include <fmt/format.h>

#include "pipeline/stages/common.hpp"
#include "shear/experiment.hpp"
#include "shear/run_dir.hpp"

namespace shearperm::pipeline {

namespace fs = std::filesystem;

namespace {

/// True when RUN/summary.json was written by a run of this scene text under this shear code.
bool is_this_run(const Context& c, const StageBasis& basis) {
  const shear::RunDir run(c.run);
  if (!fs::exists(run.band()) || !fs::exists(run.summary())) return false;
  const nlohmann::json summary = read_json(run.summary());
  if (summary.value("scene_fingerprint", "") != fingerprint_of(basis.parameters.at("scene"))) return false;
  if (!summary.contains("code") || !summary["code"].is_object()) return false;  // a run of an older shearperm: its code is not known
  for (const std::string& unit : shear::code_units())
    if (summary["code"].value(unit, "") != basis.code.at(unit)) return false;
  return true;
}

}  // namespace

std::vector<std::string> shear_overrides(const std::vector<std::string>& overrides) {
  std::vector<std::string> out;
  for (const std::string& o : overrides)  // campaign settings are not the shear run's (nor its checkpoint's)
    if (o.rfind("campaign.", 0) != 0) out.push_back(o);
  return out;
}

Stage shear_stage() {
  std::vector<std::string> code = shear::code_units();
  code.push_back("stages/shear");
  StageDecl d{"shear", {}, {"scene"}, code, {"shear/summary.json", "shear/band.json"}};
  return {d, [](Context& c) {
            // a checkpoint of this very run is continued; one of another scene or code is not
            const shear::RunDir run(c.run);
            std::error_code ec;
            if (!c.stopped_before) fs::remove(run.checkpoint(), ec), fs::remove(run.compaction_checkpoint(), ec);
            const bool resume = c.stopped_before && (fs::exists(run.checkpoint()) || fs::exists(run.compaction_checkpoint()) || fs::exists(run.compaction()));
            shear::run_experiment({c.request.scene, shear_overrides(c.request.overrides), c.run, resume, c.request.quiet, false});
            return JobCounts{1, 0};
          }};
}

bool adoptable_shear_run(const Context& c, const StageBasis& basis) { return !c.ledger.up_to_date("shear", c.fingerprint.at("shear")) && is_this_run(c, basis); }

}  // namespace shearperm::pipeline
