// shearperm micro RUN/ [--from 0.10] [--to 0.12] [--slab W] [--cell S] [--bins N]
// The micro stage of a shear run (src/shear/experiment.hpp analyse_run; micro/band_analysis.hpp):
// profiles.csv, fabric.csv and band.json. Here: the options and the JSON on stdout.
#include "common.hpp"
#include "shear/experiment.hpp"

namespace shearperm::app {

Subcommand add_micro(CLI::App& root, const GlobalOptions&) {
  auto run = std::make_shared<std::string>();
  auto opt = std::make_shared<shear::MicroOptions>();
  CLI::App* cmd = root.add_subcommand("micro", "profiles, fabric and shear band of a shear run (profiles.csv, fabric.csv, band.json)");
  cmd->add_option("run", *run, "run directory RUN/ of `shearperm shear`")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--from", opt->from, "strain of the first snapshot of the increment")->capture_default_str();
  cmd->add_option("--to", opt->to, "strain of the second snapshot (profiles, fabric and band at this one)")->capture_default_str();
  cmd->add_option("--slab", opt->slab, "slab thickness of the profiles, m (0: D50)")->capture_default_str();
  cmd->add_option("--cell", opt->cell, "edge of the unit cells, m (0: 4 D50, the paper's 4 mm)")->capture_default_str();
  cmd->add_option("--bins", opt->bins, "rose diagram bins over 180 degrees")->capture_default_str()->check(CLI::PositiveNumber);
  return {cmd, [run, opt] { emit_json(shear::analyse_run(shear::RunDir(*run), *opt), ""); }};
}

}  // namespace shearperm::app
