#include "pipeline/stages/specimen_grid.hpp"

#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"

namespace shearperm::pipeline {

std::array<int, 3> SpecimenGrid::position(std::size_t i) const {
  return {static_cast<int>(i % cells[0]), static_cast<int>((i / cells[0]) % cells[1]), static_cast<int>(i / (static_cast<std::size_t>(cells[0]) * cells[1]))};
}

voxel::Box SpecimenGrid::cell_box(std::size_t i) const {
  const std::array<int, 3> p = position(i);
  voxel::Box b;
  for (int a = 0; a < 3; ++a)
    b.lo[a] = box.lo[a] + static_cast<double>(bound(a, p[a])) * dx, b.hi[a] = box.lo[a] + static_cast<double>(bound(a, p[a] + 1)) * dx;
  return b;
}

Eigen::Vector3d SpecimenGrid::mean_cell() const {
  Eigen::Vector3d e;
  for (int a = 0; a < 3; ++a) e[a] = static_cast<double>(voxels[a]) * dx / cells[a];
  return e;
}

SpecimenGrid specimen_grid(const Snapshot& snap, double cell_size, double dx, const std::string& source) {
  SpecimenGrid g;
  g.dx = dx;
  g.box.lo = {snap.box.lo[0], snap.bottom_face, snap.box.lo[2]};
  const std::array<double, 3> extent{snap.box.hi[0] - snap.box.lo[0], snap.top_face - snap.bottom_face, snap.box.hi[2] - snap.box.lo[2]};
  for (int a = 0; a < 3; ++a) {
    g.voxels[a] = static_cast<std::int64_t>(std::floor(extent[a] / dx + 1e-9));
    g.box.hi[a] = g.box.lo[a] + static_cast<double>(g.voxels[a]) * dx;
    g.cells[a] = std::max(1, static_cast<int>(std::lround(static_cast<double>(g.voxels[a]) * dx / cell_size)));
    if (g.voxels[a] < 4 * g.cells[a])
      throw InputError(source, 0, "a specimen cell would be under four voxels across along " + std::string(kAxisName[a]), "give a smaller specimen_voxel");
  }
  return g;
}

const std::vector<std::string>& specimen_parameters() {
  static const std::vector<std::string> p = [] {
    std::vector<std::string> v = lbm_parameters();
    v.insert(v.end(), {"campaign.strains", "campaign.specimen", "campaign.specimen_voxel", "campaign.specimen_tau", "campaign.specimen_max_steps"});
    return v;
  }();
  return p;
}

/// The campaign's LBM settings at the specimen's τ.
CampaignSettings at_specimen_tau(const CampaignSettings& s) {
  CampaignSettings t = s;
  t.tau = s.specimen_tau;
  return t;
}

std::string grid_key(const SpecimenGrid& g, std::size_t cell, int axis) {
  const std::array<int, 3> p = g.position(cell);
  return fmt::format("g{}_{}_{}_{}", p[0], p[1], p[2], kAxisName[axis]);
}

}  // namespace shearperm::pipeline
