// shearperm command line: one CLI11 subcommand per file (docs/cli.md).
// Exit codes: 0 success, 2 bad input (one line on stderr), 1 any other failure.
#include <iostream>
#include <vector>

#include <omp.h>

#include "common.hpp"
#include "core/error.hpp"

int main(int argc, char** argv) {
  using namespace shearperm;
  CLI::App root{"shearperm: DEM -> voxel images -> pore morphology -> permeability (docs/cli.md)"};
  root.require_subcommand(1);
  root.fallthrough();  // global options may follow the subcommand
  app::GlobalOptions global;
  root.add_option("--threads", global.threads, "OpenMP threads (default: all cores)")->check(CLI::NonNegativeNumber);
  root.add_flag("--quiet", global.quiet, "no progress output on stderr");

  std::vector<app::Subcommand> subcommands{
      app::add_voxelize(root, global),
      app::add_morph(root, global),
      app::add_surface_reference(root, global),
      app::add_sample_packing(root, global),
      app::add_perm(root, global),
      app::add_dem(root, global),
      app::add_foam(root, global),
      app::add_shear(root, global),
      app::add_micro(root, global),
      app::add_crosscheck_yade(root, global),
      app::add_upscale(root, global),
      app::add_fit_kc(root, global),
      app::add_reproduce(root, global),
      app::add_ensemble(root, global),
      app::add_report(root, global),
  };

  try {
    root.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return root.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return root.exit(e);
  } catch (const CLI::ParseError& e) {
    // bad arguments are bad input: one line, exit 2 (the contract), not CLI11's own codes
    std::cerr << "shearperm: " << one_line(e.what()) << " (see --help)\n";
    return 2;
  }
  if (global.threads > 0) omp_set_num_threads(global.threads);
  try {
    for (auto& sc : subcommands)
      if (sc.app->parsed()) sc.run();
    return 0;
  } catch (const InputError& e) {
    std::cerr << "shearperm: " << one_line(e.what()) << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "shearperm: " << one_line(e.what()) << "\n";
    return 1;
  }
}
