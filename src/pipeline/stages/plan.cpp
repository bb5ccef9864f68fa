// The progress bar's plan: each stage's work in estimated seconds of one core, from the cells'
// voxel count and per-voxel costs measured on the default campaign (docs/cli.md, `reproduce`).
// Only the bar and its ETA use it.
#include "pipeline/stages/common.hpp"

namespace shearperm::pipeline {

void plan_progress(Context& c) {
  const std::vector<Cell>& cells = c.cells();
  if (cells.empty()) return;
  const CampaignSettings& s = c.settings;
  const double edge = cells.front().size / s.voxel, voxels = edge * edge * edge;  // of one cell
  // seconds per voxel at one thread (LBM: a whole converged solve; the block's ~5x a cell's, its
  // flow path being three cells long), measured on scenes/default.toml at 0.1 and 0.05 mm
  constexpr double kVoxelize = 2e-8, kMorph = 1e-8, kLbm = 6.5e-5, kBlockLbm = 3.2e-4, kOpenVdb = 1e-7, kOpenFoam = 2.5e-4, kFem = 0.05;
  constexpr double kSpheresPerCell = 0.2;  // seconds a cell, whatever the voxel (stages/spheres.cpp)
  c.work.voxelize = kVoxelize * voxels, c.work.morph = kMorph * voxels, c.work.lbm_cell = kLbm * voxels;
  c.work.spheres = kSpheresPerCell;
  c.work.block = kBlockLbm * 9 * voxels + kVoxelize * 9 * voxels;
  // the specimen: a grid cell at the specimen voxel; a direct solve over its ~35 cells' voxels (the
  // default scene's at 0.1 mm: ~1,200 s at two ranks along x, 275 s along y; docs/campaign.md)
  const double specimen_edge = cells.front().size / s.specimen_voxel, specimen_cell_voxels = specimen_edge * specimen_edge * specimen_edge;
  c.work.specimen_cell = kLbm * specimen_cell_voxels;
  c.work.specimen = 35 * kBlockLbm * specimen_cell_voxels;
  const double specimen_cells = 35;  // a grid of about this many cells (the default scene's, 20% strain)
  const double n_cells = static_cast<double>(cells.size()), n_strains = static_cast<double>(s.strains.size()), n_axes = static_cast<double>(s.axes.size());
  const double n_rev = static_cast<double>(rev_cells(cells).size() * s.rev_strains.size());
  double crosschecks = 0;
  if (wants(s, "openvdb")) crosschecks += n_strains * (kOpenVdb + kVoxelize) * voxels;
  if (wants(s, "openfoam")) crosschecks += 2 * kOpenFoam * voxels;
  c.progress.plan({{"voxelize", n_cells * n_strains * c.work.voxelize},
                   {"morph", n_cells * n_strains * c.work.morph},
                   {"spheres", n_cells * n_strains * c.work.spheres},
                   {"perm", n_cells * n_strains * n_axes * c.work.lbm_cell},
                   {"cells", 0.01},
                   {"upscale", n_strains * n_axes * kFem},
                   {"kc", 0.01},
                   {"rev", n_rev * c.work.lbm_cell},
                   {"block", s.block ? static_cast<double>(s.block_strains.size() * s.block_axes.size()) * c.work.block : 0.0},
                   {"specimen_cells", s.specimen ? 3 * specimen_cells * c.work.specimen_cell : 0.0},
                   {"specimen", s.specimen ? 2 * c.work.specimen : 0.0},
                   {"crosschecks", crosschecks},
                   {"calibrate", calibrate_work(c)},
                   {"results", 0.01},
                   {"report", c.request.run_report ? 15.0 : 0.0}});
}

}  // namespace shearperm::pipeline
