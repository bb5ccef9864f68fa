#pragma once
// Per-sphere bounding-box rasterization: for every sphere, test each voxel centre of its bounding
// box against the voxel-centre rule. Parallel over z-slabs (OpenMP); deterministic.
#include <vector>

#include "voxel/image.hpp"

namespace shearperm::voxel {

/// Sets to kSolid every voxel of `image` whose centre lies inside or on a sphere. The spheres are
/// taken as given (periodic copies already added, see periodic_images.hpp). Never throws.
void voxelize_raster(const std::vector<Sphere>& spheres, Image& image);

}  // namespace shearperm::voxel
