#pragma once
// A small DEM-like test image shared by the LBM tests: a dense random periodic packing of grains
// four across a 2 mm cube (d50 0.5 mm), voxelized at 0.05 mm (10 voxels per grain), periodic.
#include <cstdint>

#include "voxel/generators.hpp"
#include "voxel/voxelize.hpp"

namespace shearperm::test {

inline voxel::Image dem_like_cell(std::uint64_t seed = 2) {
  const voxel::Box cell{{0, 0, 0}, {2e-3, 2e-3, 2e-3}};
  voxel::DenseRandomSpec spec;
  spec.cell = cell;
  spec.seed = seed;
  spec.d50 = 0.5e-3;
  voxel::VoxelizeSpec vs;
  vs.box = cell;
  vs.dx = 5e-5;
  vs.method = voxel::VoxelMethod::raster;
  vs.periodic = {true, true, true};
  vs.cell = cell;
  return voxel::voxelize(voxel::dense_random_packing(spec).spheres, vs);
}

}  // namespace shearperm::test
