// shearperm dem SCENE.toml -o RUN/ [--set section.key=value ...] [--resume]
// A verification scene (src/shear/dem_run.hpp): RUN/summary.json, RUN/history.csv, RUN/checkpoint.bin
// while running. Here: the options and the JSON on stdout.
#include "common.hpp"
#include "shear/dem_run.hpp"

namespace shearperm::app {

Subcommand add_dem(CLI::App& root, const GlobalOptions& global) {
  auto opt = std::make_shared<shear::DemRequest>();
  auto scene = std::make_shared<std::string>(), output = std::make_shared<std::string>();
  CLI::App* cmd = root.add_subcommand("dem", "run a DEM verification scene (TOML): Hertz-Mindlin contacts, leap-frog");
  cmd->add_option("scene", *scene, "scene file SCENE.toml")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", *output, "run directory RUN/ (summary.json, history.csv, checkpoint.bin)")->required();
  cmd->add_option("--set", opt->overrides, "override a scene key, e.g. --set run.duration=1e-3 or --set material[0].friction=0.3");
  cmd->add_flag("--resume", opt->resume, "continue from RUN/checkpoint.bin (same scene, --set and threads): the same history as an uninterrupted run");
  return {cmd, [opt, scene, output, &global] {
            opt->scene = *scene, opt->run = *output, opt->quiet = global.quiet;
            emit_json(shear::run_dem_scene(*opt), "");
          }};
}

}  // namespace shearperm::app
