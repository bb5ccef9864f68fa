#pragma once
// Representative elementary volume (the paper's Sect. 3.2.2, Fig. 11): the viscous dissipation per
// unit volume (Eq. 14, 2 ε_ij ε_ij summed over the fluid) of cubes of growing edge centred in a
// solved cell, normalized by the whole cell's. It levels off at 1 once the cube is representative.
#include <cstdint>
#include <vector>

#include "lbm/permeability.hpp"

namespace shearperm::pipeline {

struct RevPoint {
  std::int64_t edge_voxels = 0;
  double edge_fraction = 0;           // of the cell's smallest edge
  double normalized_dissipation = 0;  // mean over the cube's voxels (solid ones count zero) / mean over the cell
};

/// `points` cubes, edges n/points, 2n/points, ..., n voxels (n the smallest edge of the simulated
/// domain; centred, whole voxels). Throws std::invalid_argument when `result` carries no per-node
/// dissipation (not percolating) or points < 1.
std::vector<RevPoint> rev_curve(const lbm::PermeabilityResult& result, int points);

}  // namespace shearperm::pipeline
