// The voxelize stage: each unit cell at each campaign strain as a binary image (seed fill at the
// campaign voxel), OUT/images/cNN_sS.mhd.
#include <map>

#include "pipeline/stages/common.hpp"
#include "voxel/metaimage_io.hpp"

namespace shearperm::pipeline {

Stage voxelize_stage() {
  StageDecl d{"voxelize", {"shear", "band"}, {"campaign.voxel", "campaign.strains"}, {"core", "voxel", "stages/voxelize"}, {}};
  return {d, [](Context& c) {
            const std::vector<Cell>& cells = c.cells();
            const std::vector<double>& strains = c.settings.strains;
            std::map<double, Snapshot> snapshots;  // read once per strain, before the jobs (read-only inside them)
            for (double s : strains) snapshots.emplace(s, read_snapshot(c.run, s));
            std::filesystem::create_directories(c.request.out / "images");
            const auto cell_of = [&](std::size_t i) -> const Cell& { return cells[i % cells.size()]; };
            const auto strain_of = [&](std::size_t i) { return strains[i / cells.size()]; };
            return cached_jobs(c, "voxelize", cells.size() * strains.size(), c.work.voxelize, [&](std::size_t i) { return cell_key(cell_of(i), strain_of(i)); },
                               [&](std::size_t i) {
                                 const Snapshot& snap = snapshots.at(strain_of(i));
                                 const voxel::Image image = voxel::voxelize(snap.spheres, snapshot_spec(cell_box(cell_of(i)), snap, c.settings.voxel));
                                 voxel::write_metaimage(image_path(c, cell_of(i), strain_of(i)), image);
                                 std::size_t solid = 0;
                                 for (auto v : image.data) solid += v != voxel::kPore;
                                 return nlohmann::json{{"voxels", image.data.size()},
                                                       {"solid_fraction", static_cast<double>(solid) / static_cast<double>(image.data.size())}};
                               });
          }};
}

}  // namespace shearperm::pipeline
