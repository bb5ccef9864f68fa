// shearperm shear SCENE.toml -o RUN/ [--set section.key=value ...] [--resume] [--compaction-only]
// The paper's simple shear test (src/shear/experiment.hpp): compaction, platens, shear, snapshots,
// band. Here: the options and the JSON on stdout.
#include "common.hpp"
#include "shear/experiment.hpp"

namespace shearperm::app {

Subcommand add_shear(CLI::App& root, const GlobalOptions& global) {
  auto opt = std::make_shared<shear::ExperimentRequest>();
  auto scene = std::make_shared<std::string>(), output = std::make_shared<std::string>();
  CLI::App* cmd = root.add_subcommand("shear", "the paper's simple shear test: packing, compaction, platens, shear, snapshots, band");
  cmd->add_option("scene", *scene, "scene file SCENE.toml")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", *output, "run directory RUN/")->required();
  cmd->add_option("--set", opt->overrides, "override a scene key, e.g. --set shear.strain=0.1");
  cmd->add_flag("--compaction-only", opt->compaction_only, "stop after the compaction (RUN/sparse.csv, scene.json, compaction.json, packing.csv)");
  cmd->add_flag("--resume", opt->resume,
                "continue from RUN/compaction.bin or RUN/checkpoint.bin (same scene, --set and threads): the same packing and history as an "
                "uninterrupted run; with neither, shear RUN/packing.csv of a finished compaction");
  return {cmd, [opt, scene, output, &global] {
            opt->scene = *scene, opt->run = *output, opt->quiet = global.quiet;
            emit_json(shear::run_experiment(*opt), "");
          }};
}

}  // namespace shearperm::app
