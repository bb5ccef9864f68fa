#pragma once
// Euler number of the pore phase from the histogram of 2x2x2 configurations (Ohser & Schladitz 2009,
// "3D Images of Materials Structures", Sect. 4.2; Legland's imEuler3d / MorphoLibJ). The pore phase
// is the foreground; everything outside the image is background (MorphoLibJ / scikit-image convention).
//
// The look-up table is derived, not typed in: a 2x2x2 window is the local neighbourhood of one lattice
// point, and the Euler characteristic V - E + F - C of the cell complex is split over windows by the
// number of windows sharing each cell:
//   6-connectivity  (voxels are vertices; face pairs, 2x2 squares and 2x2x2 cubes of foreground are
//                    the edges, faces and cells): 8χ_w = n_vox - 2 n_pairs + 4 n_squares - 8 n_cubes
//   26-connectivity (voxels are closed unit cubes; the window centre is a vertex of the union if any
//                    voxel is set, its 6 half-edges, 12 quarter-faces and 8 eighth-cubes likewise):
//                    8χ_w = 8 any - 4 n_halfspaces_any + 2 n_pairs_any - n_vox
// χ(image) = Σ_windows χ_w over every window that meets the image (the image padded by background).
#include <array>
#include <cstdint>

#include "voxel/image.hpp"

namespace shearperm::voxel {

/// 8 × the Euler contribution of each of the 256 configurations (bit b = dx + 2dy + 4dz set when the
/// voxel at offset (dx,dy,dz) of the window is foreground). `connectivity` is 6 or 26, else throws
/// std::invalid_argument.
std::array<int, 256> euler_lut_times8(int connectivity);

/// Histogram of the 2x2x2 configurations of the pore phase over the padded image.
std::array<std::int64_t, 256> pore_configuration_histogram(const Image& image);

/// Euler number of the pore phase for 6- or 26-connectivity.
std::int64_t euler_number(const std::array<std::int64_t, 256>& histogram, int connectivity);
std::int64_t euler_number(const Image& image, int connectivity);

}  // namespace shearperm::voxel
