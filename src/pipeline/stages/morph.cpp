// The morph stage: the pore measures of every cell image (porosity, percolating porosity, Euler
// numbers for 6- and 26-connected pores, Crofton surface area, surface / pore volume).
#include "pipeline/stages/common.hpp"
#include "voxel/metaimage_io.hpp"
#include "voxel/morphology.hpp"

namespace shearperm::pipeline {

Stage morph_stage() {
  StageDecl d{"morph", {"band", "voxelize"}, {"campaign.strains"}, {"core", "voxel", "stages/morph"}, {}};
  return {d, [](Context& c) {
            const std::vector<Cell>& cells = c.cells();
            const std::vector<double>& strains = c.settings.strains;
            const auto cell_of = [&](std::size_t i) -> const Cell& { return cells[i % cells.size()]; };
            const auto strain_of = [&](std::size_t i) { return strains[i / cells.size()]; };
            return cached_jobs(c, "morph", cells.size() * strains.size(), c.work.morph, [&](std::size_t i) { return cell_key(cell_of(i), strain_of(i)); },
                               [&](std::size_t i) { return voxel::to_json(voxel::measure_pore_space(voxel::read_metaimage(image_path(c, cell_of(i), strain_of(i))))); });
          }};
}

}  // namespace shearperm::pipeline
