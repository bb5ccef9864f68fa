#include "dem/deforming_cell.hpp"

#include <cstddef>
#include <cstdint>
#include <stdexcept>

namespace shearperm::dem {

void DeformingCell::set_rate(const Vec3& rate, const shearperm::PeriodicBox& box) {
  for (int a = 0; a < 3; ++a)
    if (rate[a] != 0 && !box.periodic[a]) throw std::invalid_argument("only periodic axes of the box can be strained");
  rate_ = rate;
}

void DeformingCell::apply(const Vec3& factor, shearperm::PeriodicBox& box, std::vector<Vec3>& position, std::vector<Vec3>& follower, bool parallel) {
  // the build positions move with the cell, so that the rebuild test sees only the grains' own
  // motion (the neighbour list keeps the cell's stretch since the build beside them)
  const auto n = static_cast<std::int64_t>(position.size());
#pragma omp parallel for schedule(static) if (parallel)
  for (std::int64_t ii = 0; ii < n; ++ii)
    for (int a = 0; a < 3; ++a) {
      auto& x = position[static_cast<std::size_t>(ii)][a];
      x = box.lo[a] + (x - box.lo[a]) * factor[a];
      auto& b = follower[static_cast<std::size_t>(ii)][a];
      b = box.lo[a] + (b - box.lo[a]) * factor[a];
    }
  for (int a = 0; a < 3; ++a) box.hi[a] = box.lo[a] + box.length(a) * factor[a];
}

}  // namespace shearperm::dem
