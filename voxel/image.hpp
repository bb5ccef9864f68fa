#pragma once
// Binary voxel images: 0 = pore, 255 = solid (the paper's b values), x fastest.
#include <cstdint>
#include <vector>

#include "voxel/geometry.hpp"

namespace shearperm::voxel {

inline constexpr std::uint8_t kPore = 0;
inline constexpr std::uint8_t kSolid = 255;

struct Image {
  VoxelGrid grid;
  std::vector<std::uint8_t> data;  // grid.size() values, kPore or kSolid

  Image() = default;
  explicit Image(const VoxelGrid& g, std::uint8_t fill = kPore) : grid(g), data(g.size(), fill) {}
  std::uint8_t& at(std::int64_t i, std::int64_t j, std::int64_t k) { return data[grid.index(i, j, k)]; }
  std::uint8_t at(std::int64_t i, std::int64_t j, std::int64_t k) const { return data[grid.index(i, j, k)]; }
};

/// Number of voxels that differ between two images of the same grid.
std::size_t count_differences(const Image& a, const Image& b);

}  // namespace shearperm::voxel
