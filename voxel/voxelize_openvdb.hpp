#pragma once
// Cross-check voxelizer through OpenVDB: openvdb::tools::ParticlesToLevelSet builds the narrow-band
// signed distance of the union of the spheres, which is then read back as a dense mask (solid
// where the distance at the voxel centre is <= 0). The only translation unit that includes
// OpenVDB (40-60 s to compile).
//
// Two conventions are reconciled here: OpenVDB puts index point (i,j,k) at transform(i,j,k), so the
// transform is scale(dx) then a translation to the first voxel centre, origin + dx/2; and
// ParticlesToLevelSet skips particles with a radius below Rmin = 1.5 voxels by default, so Rmin is
// lowered to zero. What remains is float round-off of the distance near the surface (see the tests).
#include <vector>

#include "voxel/image.hpp"

namespace shearperm::voxel {

/// Sets to kSolid the voxels of `image` whose centre has a non-positive OpenVDB level-set value.
/// Throws RuntimeError if OpenVDB reports particles it ignored.
void voxelize_openvdb(const std::vector<Sphere>& spheres, Image& image);

}  // namespace shearperm::voxel
