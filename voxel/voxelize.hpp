#pragma once
// One entry point for the three voxelizers: packing + box + voxel size -> binary image.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "voxel/image.hpp"

namespace shearperm::voxel {

enum class VoxelMethod { seedfill, raster, openvdb };

/// Parses "seedfill", "raster" or "openvdb"; throws InputError otherwise (or when OpenVDB was not built).
VoxelMethod parse_voxel_method(const std::string& name);
std::string to_string(VoxelMethod m);
bool openvdb_available();

struct VoxelizeSpec {
  Box box;                                         // the image box
  double dx = 0;                                   // voxel edge [m]
  VoxelMethod method = VoxelMethod::seedfill;
  std::array<bool, 3> periodic{false, false, false};
  std::optional<Box> cell;                         // periodic DEM cell (required when any axis is periodic)
};

/// Peak memory voxelize will take for `spec` (bytes): the image (1 byte per voxel) and, for the
/// OpenVDB method, the level set's narrow band copied into it (counted as a second byte per voxel, an
/// upper bound). Throws InputError for a bad box or voxel size, as voxelize does.
std::uint64_t voxelize_memory_bytes(const VoxelizeSpec& spec);

/// Builds the image. Throws InputError for a bad box/voxel size or a periodic axis without a cell.
Image voxelize(const std::vector<Sphere>& spheres, const VoxelizeSpec& spec);

}  // namespace shearperm::voxel
