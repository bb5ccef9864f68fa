// The perm stage: the D3Q19 LBM permeability of every cell image along each campaign axis.
#include "pipeline/stages/common.hpp"
#include "voxel/metaimage_io.hpp"

namespace shearperm::pipeline {

/// The LBM settings every solve of the campaign reads (perm, rev, block, calibrate).
const std::vector<std::string>& lbm_parameters() {
  static const std::vector<std::string> p = {"campaign.collision", "campaign.tau", "campaign.boundary", "campaign.tolerance", "campaign.max_steps"};
  return p;
}

Stage perm_stage() {
  StageDecl d{"perm", {"band", "voxelize"}, lbm_parameters(), {"core", "voxel", "lbm", "stages/perm"}, {}};
  d.parameters.insert(d.parameters.end(), {"campaign.axes", "campaign.strains"});
  return {d, [](Context& c) {
            const std::vector<Cell>& cells = c.cells();
            const CampaignSettings& s = c.settings;
            const std::size_t per_axis = cells.size() * s.strains.size();
            // job i: axis i / per_axis, strain (i % per_axis) / cells, cell i % cells
            const auto cell_of = [&](std::size_t i) -> const Cell& { return cells[(i % per_axis) % cells.size()]; };
            const auto strain_of = [&](std::size_t i) { return s.strains[(i % per_axis) / cells.size()]; };
            const auto axis_of = [&](std::size_t i) { return s.axes[i / per_axis]; };
            return cached_jobs(c, "perm", per_axis * s.axes.size(), c.work.lbm_cell, [&](std::size_t i) { return perm_key(cell_of(i), strain_of(i), axis_of(i)); },
                               [&](std::size_t i) { return permeability_of(voxel::read_metaimage(image_path(c, cell_of(i), strain_of(i))), axis_of(i), s); });
          }};
}

}  // namespace shearperm::pipeline
