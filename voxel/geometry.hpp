#pragma once
// Plain geometric types of the voxel stage: spheres, axis-aligned boxes and the voxel grid.
// SI units throughout (metres).
#include <array>
#include <cstddef>
#include <cstdint>

namespace shearperm::voxel {

struct Sphere {
  double x = 0, y = 0, z = 0;  // centre [m]
  double r = 0;                // radius [m]
};

/// Axis-aligned box [lo, hi].
struct Box {
  std::array<double, 3> lo{0, 0, 0};
  std::array<double, 3> hi{0, 0, 0};
  double length(int axis) const { return hi[axis] - lo[axis]; }
  double volume() const { return length(0) * length(1) * length(2); }
};

/// A regular grid of cubic voxels. Voxel (i,j,k) has its centre at origin + (i+0.5, j+0.5, k+0.5)·dx
/// (docs/formats.md); `origin` is the box corner, not the first centre.
struct VoxelGrid {
  std::array<std::int64_t, 3> n{0, 0, 0};
  double dx = 0;
  std::array<double, 3> origin{0, 0, 0};

  std::size_t size() const { return static_cast<std::size_t>(n[0] * n[1] * n[2]); }
  std::size_t index(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return static_cast<std::size_t>(i + n[0] * (j + n[1] * k));
  }
  double centre(int axis, std::int64_t i) const { return origin[axis] + (static_cast<double>(i) + 0.5) * dx; }
  Box box() const {
    Box b;
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = origin[a];
      b.hi[a] = origin[a] + static_cast<double>(n[a]) * dx;
    }
    return b;
  }
  double voxel_volume() const { return dx * dx * dx; }
};

/// Builds the grid that tiles `box` with voxels of edge `dx`. Throws InputError when dx <= 0, the box
/// is empty, or a box edge is not a whole number of voxels (relative mismatch above 1e-6).
VoxelGrid grid_for_box(const Box& box, double dx);

}  // namespace shearperm::voxel
