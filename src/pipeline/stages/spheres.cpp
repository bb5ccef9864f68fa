// The spheres stage: the exact-geometry pore measures of every cell at every campaign strain, from
// the snapshot's spheres instead of the image (voxel/surface_reference.hpp): porosity, the union's
// surface area inside the cell and S/V over the cell's pore volume. They are what the voxel measures
// of the morph stage estimate, so cells.csv and the headline can show the voxel's own error beside
// the paper's numbers. Independent of campaign.voxel: a new voxel does not rerun it.
#include "pipeline/stages/common.hpp"
#include "voxel/periodic_images.hpp"
#include "voxel/surface_reference.hpp"

namespace shearperm::pipeline {
namespace {

// Monte Carlo sizes: ~0.07% standard error on the area of a 4 mm cell (~200 spheres), ~0.2% by
// the binomial bound on its pore volume (the stratified error is well below it); ~0.2 s a cell on
// one core.
constexpr std::int64_t kAreaSamplesPerSphere = 5000;
constexpr int kVolumeStrataPerAxis = 80;

nlohmann::json exact_measures(const Snapshot& snap, const voxel::Box& cell) {
  const auto spheres = voxel::spheres_meeting_box(snap.spheres, cell, {true, false, true}, snap.box);
  const voxel::SpherePoreMeasures m = voxel::sphere_pore_measures(spheres, cell, kAreaSamplesPerSphere, kVolumeStrataPerAxis, 1);
  nlohmann::json j = voxel::to_json(m);
  j["spheres"] = spheres.size();
  return j;
}

}  // namespace

Stage spheres_stage() {
  StageDecl d{"spheres", {"shear", "band"}, {"campaign.strains"}, {"core", "voxel", "stages/spheres"}, {}};
  return {d, [](Context& c) {
            const std::vector<Cell>& cells = c.cells();
            const std::vector<double>& strains = c.settings.strains;
            std::map<double, Snapshot> snapshots;  // read once per strain, before the jobs (read-only inside them)
            for (double s : strains) snapshots.emplace(s, read_snapshot(c.run, s));
            const auto cell_of = [&](std::size_t i) -> const Cell& { return cells[i % cells.size()]; };
            const auto strain_of = [&](std::size_t i) { return strains[i / cells.size()]; };
            return cached_jobs(c, "spheres", cells.size() * strains.size(), c.work.spheres, [&](std::size_t i) { return cell_key(cell_of(i), strain_of(i)); },
                               [&](std::size_t i) { return exact_measures(snapshots.at(strain_of(i)), cell_box(cell_of(i))); });
          }};
}

}  // namespace shearperm::pipeline
