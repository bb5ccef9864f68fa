// shearperm command line: one CLI11 subcommand per file (docs/cli.md).
// Exit codes: 0 success, 2 bad input (one line on stderr), 1 any other failure.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <omp.h>

#include "common.hpp"
#include "core/error.hpp"
#include "lbm/mpi_communicator.hpp"

namespace {

/// Under mpirun: only `perm` runs over ranks. A failure on any rank ends every rank's run: that
/// rank prints one line naming itself and aborts the job, so no rank waits forever in a collective.
int run_on_ranks(std::vector<shearperm::app::Subcommand>& subcommands, shearperm::lbm::MpiSession& mpi) {
  using namespace shearperm;
  const lbm::Communicator& world = mpi.world();
  const std::string who = "shearperm: rank " + std::to_string(world.rank()) + " of " + std::to_string(world.size()) + ": ";
  for (auto& sc : subcommands) {
    if (!sc.app->parsed()) continue;
    if (sc.app->get_name() != "perm" && sc.app->get_name() != "reproduce")
      mpi.abort_all(who + "`" + sc.app->get_name() + "` runs on one rank only; run it without mpirun (`perm` and `reproduce` run over ranks)", 2);
    try {
      sc.run();
    } catch (const InputError& e) {
      mpi.abort_all(who + one_line(e.what()), 2);
    } catch (const std::exception& e) {
      mpi.abort_all(who + one_line(e.what()), 1);
    }
  }
  return 0;
}

}  // namespace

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
    // bad arguments are bad input: one line, exit 2 (the contract), not CLI11's own codes; under
    // mpirun every rank meets them, and rank 0 speaks for all
    if (lbm::launcher_rank() == 0) std::cerr << "shearperm: " << one_line(e.what()) << " (see --help)\n";
    return 2;
  }
  if (global.threads > 0) omp_set_num_threads(global.threads);
  std::unique_ptr<lbm::MpiSession> mpi;
  try {
    mpi = std::make_unique<lbm::MpiSession>();
  } catch (const std::exception& e) {
    std::cerr << "shearperm: " << one_line(e.what()) << "\n";
    return 1;
  }
  global.world = &mpi->world();
  if (global.world->distributed()) return run_on_ranks(subcommands, *mpi);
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
