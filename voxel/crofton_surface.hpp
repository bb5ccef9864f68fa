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
// Only transitions between two voxels of the image count (the image border is not surface), so each
// direction sees the surface of its own region R_d: the box shrunk by dx/2 on both sides along
// every axis that v_d steps on (x-lines cover x from the first voxel centre to the last, and all of
// y and z; the cube diagonals, the hull of the voxel centres). An area per volume or per pore
// volume must divide by the volume of the same regions, weighted as the area is:
// V = Σ_d w_d |R_d| (crofton_region below). Dividing by the whole image's pore volume instead biases
// S/V low by the border strips: Σ_d w_d |R_d| = 1 - 2.0 dx / L of a cube of edge L (the axes, face
// and cube diagonals shrink 1, 2 and 3 of its edges; 5% on a 4 mm cell at 0.1 mm).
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

/// The region the area above is counted in: its volume Σ_d w_d |R_d| and its pore volume
/// Σ_d w_d Vp(R_d), each pore voxel weighted by the fraction of its cube inside R_d (1/2 at the
/// first and last voxel along a shrunk axis: the trapezoid rule between the centres) [m³].
struct CroftonRegion {
  double volume = 0;
  double pore_volume = 0;
};
CroftonRegion crofton_region(const Image& image);

}  // namespace shearperm::voxel
