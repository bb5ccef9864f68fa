#pragma once
// What the two specimen stages share (specimen_cells.cpp, specimen.cpp): the specimen's box and its
// grid of cells, their keys, the stages' parameters and the LBM settings at the specimen's τ.
// The grid: along x and z the periodic cell, along y platen to platen, each cut to whole voxels (the
// wrap and the top platen lose under one) and divided into the whole number of cells nearest to the
// campaign's cell size, their edges whole voxels as even as that allows (they differ by one voxel
// at most; e.g. 59 voxels as 20, 20 and 19): the same box the direct solves see. The FEM takes the
// cells as equal, of the mean edge.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pipeline/stages/common.hpp"

namespace shearperm::pipeline {

struct SpecimenGrid {
  voxel::Box box;                        // the specimen image's box
  double dx = 0;
  std::array<std::int64_t, 3> voxels{};  // of the box along x, y, z
  std::array<int, 3> cells{};            // along x, y, z
  std::size_t count() const { return static_cast<std::size_t>(cells[0]) * cells[1] * cells[2]; }
  std::array<int, 3> position(std::size_t i) const;
  /// The first voxel of cell `k` along `a` (k = cells[a]: the end).
  std::int64_t bound(int a, int k) const { return voxels[a] * k / cells[a]; }
  voxel::Box cell_box(std::size_t i) const;
  /// The FEM's cell: the mean edge along each axis.
  Eigen::Vector3d mean_cell() const;
};

/// The grid of `snap`'s specimen at voxel `dx`, cells near `cell_size`. Throws InputError (naming
/// `source`) when a cell would be under four voxels across.
SpecimenGrid specimen_grid(const Snapshot& snap, double cell_size, double dx, const std::string& source);
/// A grid cell's job key along `axis`: gI_J_L_AXIS.
std::string grid_key(const SpecimenGrid& g, std::size_t cell, int axis);
/// The parameters both stages read: the LBM's, the strains and the specimen_* keys.
const std::vector<std::string>& specimen_parameters();
/// The campaign's LBM settings at the specimen's τ.
CampaignSettings at_specimen_tau(const CampaignSettings& s);

}  // namespace shearperm::pipeline
