// shearperm reproduce SCENE.toml -o OUT/ [--from STAGE] [--only STAGE] [--set key=value ...]
// The paper's campaign on one scene (src/pipeline/campaign.hpp): the shear run into OUT/shear/,
// then the unit cells over strain, their pore measures and permeabilities, the upscaling and the
// Kozeny-Carman fit, the headline numbers in OUT/results.json; cached and resumable per stage.
#include "common.hpp"
#include "pipeline/campaign.hpp"

namespace shearperm::app {

Subcommand add_reproduce(CLI::App& root, const GlobalOptions& global) {
  struct Options {
    std::string scene, out, from, only;
    std::vector<std::string> overrides;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = root.add_subcommand("reproduce", "the paper's campaign: shear, unit cells over strain, pore measures, LBM, upscaling, Kozeny-Carman, results.json");
  cmd->add_option("scene", o->scene, "scene file SCENE.toml (its [campaign] section, docs/formats.md)")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->out, "campaign directory OUT/")->required();
  cmd->add_option("--from", o->from, "rerun this stage and every later one (shear, band, voxelize, morph, perm, upscale, kc, rev, results)");
  cmd->add_option("--only", o->only, "run this stage alone (the earlier ones must be up to date)");
  cmd->add_option("--set", o->overrides, "override a scene key, e.g. --set campaign.voxel=0.05e-3");
  return {cmd, [o, &global] {
    pipeline::CampaignRequest r;
    r.scene = o->scene, r.out = o->out, r.overrides = o->overrides, r.from = o->from, r.only = o->only, r.quiet = global.quiet;
    r.run_shear = [o, &global](const std::filesystem::path& run_dir, bool resume) {
      ShearOptions s;
      s.scene = o->scene, s.output = run_dir.string(), s.resume = resume;
      for (const std::string& set : o->overrides)  // campaign settings are not the shear run's (nor its checkpoint's)
        if (set.rfind("campaign.", 0) != 0) s.overrides.push_back(set);
      run_shear(s, global.quiet);
    };
    emit_json(pipeline::run_campaign(r), "");
  }};
}

}  // namespace shearperm::app
