#pragma once
// Near pairs of spheres from a cell list (the DEM's Verlet list, the packing generator's overlap list) (Allen & Tildesley 1987, Sect. 5.3): every pair whose
// surfaces are closer than `skin`, found by binning centres into cells no smaller than the largest
// interaction range. The list stays valid until some particle has moved skin/2 since the build.
#include <cstdint>
#include <vector>

#include "core/periodic_box.hpp"
#include <Eigen/Core>

namespace shearperm {

constexpr std::int32_t kParallelPairsMin = 2048;

struct PairIndex {
  std::int32_t i, j;  // i < j
  bool operator<(const PairIndex& o) const { return i != o.i ? i < o.i : j < o.j; }
  bool operator==(const PairIndex& o) const { return i == o.i && j == o.j; }
};

/// All pairs i < j with |minimum image of x_j - x_i| < r_i + r_j + skin, sorted by (i, j).
/// Positions must already be wrapped into the box along its periodic axes. From kParallelPairsMin
/// particles up the search runs over OpenMP threads; the list is the same for any thread count.
std::vector<PairIndex> build_pairs(const std::vector<Eigen::Vector3d>& position, const std::vector<double>& radius, const PeriodicBox& box,
                                   double skin);

}  // namespace shearperm
