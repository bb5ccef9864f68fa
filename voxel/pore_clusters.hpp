#pragma once
// Connected pore clusters (6-connected, face neighbours) and the porosity of those that percolate,
// i.e. touch both image faces normal to an axis.
#include <array>
#include <cstdint>
#include <vector>

#include "voxel/image.hpp"

namespace shearperm::voxel {

struct PoreClusters {
  std::vector<std::int32_t> label;   // per voxel: -1 for solid, else cluster id 0..count-1
  std::vector<std::int64_t> size;    // voxels per cluster
  std::size_t count() const { return size.size(); }
};

/// Labels the 6-connected components of the pore phase (ids in scan order, deterministic).
PoreClusters label_pore_clusters(const Image& image);

/// Fraction of all voxels that belong to a cluster touching both faces normal to `axis` (0, 1, 2).
double percolating_porosity(const Image& image, const PoreClusters& clusters, int axis);

/// Fraction of voxels that are pore.
double porosity(const Image& image);

}  // namespace shearperm::voxel
