#pragma once
// Spheres as the image box sees them: for each periodic axis of the DEM cell, a sphere that crosses
// a periodic face also appears shifted by the cell length on the other side (docs/cli.md, voxelize --periodic).
#include <array>
#include <vector>

#include "voxel/geometry.hpp"

namespace shearperm::voxel {

/// Every sphere, and every periodic copy of it (shifts by whole cell lengths along the periodic axes),
/// whose bounding box meets `box`. Non-periodic axes keep the sphere where it is. Throws InputError
/// when a periodic axis has a cell length <= 0.
std::vector<Sphere> spheres_meeting_box(const std::vector<Sphere>& spheres, const Box& box,
                                        const std::array<bool, 3>& periodic, const Box& cell);

}  // namespace shearperm::voxel
