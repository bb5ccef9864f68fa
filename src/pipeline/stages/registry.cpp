// The campaign's stage graph: every stage in run order (each declares its inputs, so the order is
// checked to be a topological one when the graph is built).
#include "pipeline/stages/common.hpp"

namespace shearperm::pipeline {

const std::vector<Stage>& campaign_stage_list() {
  static const std::vector<Stage> stages = [] {
    std::vector<Stage> list = {shear_stage(), band_stage(),        voxelize_stage(),  morph_stage(),   spheres_stage(), perm_stage(),
                               cells_stage(), upscale_stage(),     kc_stage(),        rev_stage(),     block_stage(),
                               specimen_cells_stage(), specimen_stage(), crosschecks_stage(), calibrate_stage(), results_stage(), report_stage()};
    // every body but the report's calls the shared readers and solves of stages/common.cpp
    for (Stage& s : list)
      if (s.decl.name != "report") s.decl.code.push_back("stages/common");
    return list;
  }();
  return stages;
}

}  // namespace shearperm::pipeline
