// The specimen_cells stage (with [campaign] specimen = true; beyond the paper): a grid of unit cells
// covering the whole sheared specimen at the last strain exactly (specimen_grid.hpp), each
// voxelized and solved along x, y and z as the campaign solves its cells (pressure faces, no-slip
// sides), at the specimen's voxel and τ: the paper's method applied to the whole specimen, which
// the specimen stage sets beside the direct solve. Jobs farmed over MPI ranks.
#include "pipeline/stages/specimen_grid.hpp"

namespace shearperm::pipeline {

Stage specimen_cells_stage() {
  StageDecl d{"specimen_cells", {"shear", "band"}, specimen_parameters(), {"core", "voxel", "lbm", "stages/specimen_grid", "stages/specimen_cells"}, {}};
  return {d, [](Context& c) -> JobCounts {
            const CampaignSettings& s = c.settings;
            if (!s.specimen) return {};
            const Snapshot snap = read_snapshot(c.run, s.strains.back());
            const SpecimenGrid g = specimen_grid(snap, c.cells().front().size, s.specimen_voxel, (c.request.out / "cells.json").string());
            const CampaignSettings at_tau = at_specimen_tau(s);
            const auto cell_of = [](std::size_t i) { return i / 3; };
            const auto axis_of = [](std::size_t i) { return static_cast<int>(i % 3); };
            return cached_jobs(c, "specimen_cells", 3 * g.count(), c.work.specimen_cell, [&](std::size_t i) { return grid_key(g, cell_of(i), axis_of(i)); },
                               [&](std::size_t i) {
                                 const voxel::Image image = voxel::voxelize(snap.spheres, snapshot_spec(g.cell_box(cell_of(i)), snap, s.specimen_voxel));
                                 const lbm::PermeabilityResult p = solve_permeability(image, axis_of(i), at_tau);
                                 return nlohmann::json{{"k", p.k}, {"porosity", p.porosity}, {"converged", p.converged}, {"steps", p.steps}};
                               });
          }};
}

}  // namespace shearperm::pipeline
