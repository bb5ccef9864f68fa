#pragma once
// Surface area of the pore-solid interface by the discrete Crofton formula with 13 directions and
// Legland's weights (Legland, Kiêu & Devaux 2007, "Computation of Minkowski measures on 2D and 3D
// binary images", Image Anal. Stereol. 26:83-92; MorphoLibJ IntrinsicVolumes3D).
//
// Cauchy-Crofton: S = 4 ⟨A_proj⟩ over directions; along lattice direction v_d the transitions N_d
// between pore and solid, times the area 1/|v_d| (voxel units) that each line stands for, sum to
// 2 A_proj(v_d). Hence S = 2 Σ_d w_d N_d / |v_d| · dx², with w_d the fraction of the unit sphere in the
// Voronoi cell of ±v_d (3 axes: 2 × 0.04577789120476, 6 face diagonals: 2 × 0.03698062787608,
// 4 cube diagonals: 2 × 0.03519563978232; Σ w_d = 1).
//
// Only transitions between two voxels of the image count (the image border is not surface), so the
// estimate is that of the surface inside the convex hull of the voxel centres, the box shrunk by
// dx/2 on every side.
#include <array>
#include <cstdint>

#include "voxel/image.hpp"

namespace shearperm::voxel {

struct CroftonDirection {
  std::array<int, 3> step;
  double weight;  // w_d
};

/// The 13 directions and their weights.
const std::array<CroftonDirection, 13>& crofton_directions();

/// Pore-solid transitions along each of the 13 directions.
std::array<std::int64_t, 13> count_transitions(const Image& image);

/// Surface area [m²].
double crofton_surface_area(const Image& image);

}  // namespace shearperm::voxel
