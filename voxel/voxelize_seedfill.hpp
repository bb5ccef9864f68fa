#pragma once
// The paper's seed-fill voxelizer (Algorithm 1, Sect. 2.2), made iterative and made correct.
//
// The paper grows each sphere's region recursively from the voxel holding its centre, stopping at
// voxels that are already solid and at voxels outside the closest sphere. Three places where that
// sketch fails, and what this version does instead:
//  - recursion depth grows with the sphere volume (a 1 mm grain at 0.01 mm is ~500,000 voxels deep):
//    an explicit stack replaces it;
//  - a sphere whose centre lies outside the box has no centre voxel: the seed is the voxel of the
//    clipped bounding range closest to the centre along each axis, which lies inside the clipped
//    digital ball whenever that ball is not empty (each per-axis term is minimized separately);
//  - stopping at already-solid voxels leaves a sphere's part that is reachable only through a
//    neighbour's voxels unfilled: each fill keeps its own visited mask and passes through solid voxels.
// The fill is 6-connected. The clipped digital ball is 6-connected because, with the shared
// monotone per-axis terms (voxel_centre_rule.hpp), every row of it is an interval about the
// centre's nearest index and the rows of adjacent lines and planes nest.
#include <vector>

#include "voxel/image.hpp"

namespace shearperm::voxel {

/// Sets to kSolid every voxel of `image` whose centre lies inside or on a sphere, by one flood fill
/// per sphere. Same result as voxelize_raster, voxel for voxel. Never throws (but for bad_alloc).
void voxelize_seedfill(const std::vector<Sphere>& spheres, Image& image);

}  // namespace shearperm::voxel
