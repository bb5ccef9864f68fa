#include "voxel/voxel_centre_rule.hpp"

#include <algorithm>

namespace shearperm::voxel {

CentreRule::CentreRule(const VoxelGrid& grid) : grid_(grid) {
  for (int a = 0; a < 3; ++a) {
    centres_[a].resize(static_cast<std::size_t>(grid.n[a]));
    for (std::int64_t i = 0; i < grid.n[a]; ++i) centres_[a][static_cast<std::size_t>(i)] = grid.centre(a, i);
  }
}

IndexRange CentreRule::candidates(int axis, double c, double r) const {
  const double lo = std::floor((c - r - grid_.origin[axis]) / grid_.dx - 0.5) - 1.0;
  const double hi = std::ceil((c + r - grid_.origin[axis]) / grid_.dx - 0.5) + 1.0;
  const double last = static_cast<double>(grid_.n[axis] - 1);
  IndexRange range;
  range.lo = static_cast<std::int64_t>(std::max(lo, 0.0));
  range.hi = static_cast<std::int64_t>(std::min(hi, last));
  if (hi < 0.0 || lo > last) range = IndexRange{};
  return range;
}

std::int64_t CentreRule::closest(int axis, double c, IndexRange range) const {
  const double guess = std::floor((c - grid_.origin[axis]) / grid_.dx);
  const auto g = static_cast<std::int64_t>(std::clamp(guess, static_cast<double>(range.lo), static_cast<double>(range.hi)));
  std::int64_t best = g;
  for (std::int64_t i = std::max(range.lo, g - 1); i <= std::min(range.hi, g + 1); ++i)
    if (axis_term(axis, i, c) < axis_term(axis, best, c)) best = i;
  return best;
}

}  // namespace shearperm::voxel
