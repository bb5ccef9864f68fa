#pragma once
// The one voxel-centre rule every voxelizer shares (docs/formats.md): voxel (i,j,k) is solid iff
// its centre lies inside or on a sphere. Evaluated as ((dx² + dy²) + dz²) <= r² from per-axis terms
// precomputed in one place, so that the seed-fill, raster and other exact voxelizers agree bit for
// bit. The per-axis terms are monotone in |i - centre| (IEEE rounding is monotone), which keeps the
// digitized ball, clipped to any box, face-connected (see voxelize_seedfill.hpp).
#include <cmath>
#include <cstdint>
#include <vector>

#include "voxel/geometry.hpp"

namespace shearperm::voxel {

/// Inclusive index range [lo, hi] along one axis; empty when lo > hi.
struct IndexRange {
  std::int64_t lo = 0, hi = -1;
  bool empty() const { return lo > hi; }
};

class CentreRule {
public:
  explicit CentreRule(const VoxelGrid& grid);

  const VoxelGrid& grid() const { return grid_; }
  double centre(int axis, std::int64_t i) const { return centres_[axis][static_cast<std::size_t>(i)]; }

  /// Squared distance of one coordinate of voxel centre i from c.
  double axis_term(int axis, std::int64_t i, double c) const {
    const double d = centre(axis, i) - c;
    return d * d;
  }
  /// The rule itself, from the three per-axis terms.
  static bool inside(double tx, double ty, double tz, double r) { return (tx + ty) + tz <= r * r; }

  bool inside(std::int64_t i, std::int64_t j, std::int64_t k, const Sphere& s) const {
    return inside(axis_term(0, i, s.x), axis_term(1, j, s.y), axis_term(2, k, s.z), s.r);
  }

  /// Voxel indices along `axis` whose centres may lie within r of c (conservative, clamped to the grid).
  IndexRange candidates(int axis, double c, double r) const;

  /// The index in `range` whose centre is closest to c along `axis` (argmin of axis_term).
  std::int64_t closest(int axis, double c, IndexRange range) const;

private:
  VoxelGrid grid_;
  std::vector<double> centres_[3];
};

}  // namespace shearperm::voxel
