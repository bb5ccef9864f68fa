#include "voxel/voxelize_raster.hpp"

#include <algorithm>

#include <omp.h>

#include "voxel/voxel_centre_rule.hpp"

namespace shearperm::voxel {

void voxelize_raster(const std::vector<Sphere>& spheres, Image& image) {
  const CentreRule rule(image.grid);
  const VoxelGrid& g = image.grid;
#pragma omp parallel
  {
    // each thread owns a slab of z planes: no two threads write the same voxel
    const auto threads = static_cast<std::int64_t>(omp_get_num_threads());
    const auto t = static_cast<std::int64_t>(omp_get_thread_num());
    const std::int64_t slab_lo = g.n[2] * t / threads;
    const std::int64_t slab_hi = g.n[2] * (t + 1) / threads - 1;
    for (const Sphere& s : spheres) {
      IndexRange rk = rule.candidates(2, s.z, s.r);
      rk.lo = std::max(rk.lo, slab_lo);
      rk.hi = std::min(rk.hi, slab_hi);
      if (rk.empty()) continue;
      const IndexRange ri = rule.candidates(0, s.x, s.r);
      const IndexRange rj = rule.candidates(1, s.y, s.r);
      if (ri.empty() || rj.empty()) continue;
      const double r2 = s.r * s.r;
      for (std::int64_t k = rk.lo; k <= rk.hi; ++k) {
        const double tz = rule.axis_term(2, k, s.z);
        if (tz > r2) continue;
        for (std::int64_t j = rj.lo; j <= rj.hi; ++j) {
          const double ty = rule.axis_term(1, j, s.y);
          if (ty + tz > r2) continue;
          std::uint8_t* row = &image.data[g.index(0, j, k)];
          for (std::int64_t i = ri.lo; i <= ri.hi; ++i)
            if (CentreRule::inside(rule.axis_term(0, i, s.x), ty, tz, s.r)) row[i] = kSolid;
        }
      }
    }
  }
}

}  // namespace shearperm::voxel
