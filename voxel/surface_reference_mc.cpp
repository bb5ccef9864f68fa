#include <cmath>
#include <numbers>
#include <random>

#include "voxel/surface_reference.hpp"

namespace shearperm::voxel {
namespace {

bool in_box(const Box& b, double x, double y, double z) {
  return x > b.lo[0] && x < b.hi[0] && y > b.lo[1] && y < b.hi[1] && z > b.lo[2] && z < b.hi[2];
}

/// For each sphere, the others whose ball meets it (candidates for covering its surface). O(N²): the
/// reference is run on unit cells of a few hundred spheres.
std::vector<std::vector<std::size_t>> overlapping_neighbours(const std::vector<Sphere>& s) {
  std::vector<std::vector<std::size_t>> nb(s.size());
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      const double dx = s[i].x - s[j].x, dy = s[i].y - s[j].y, dz = s[i].z - s[j].z;
      const double reach = s[i].r + s[j].r;
      if (dx * dx + dy * dy + dz * dz < reach * reach) {
        nb[i].push_back(j);
        nb[j].push_back(i);
      }
    }
  return nb;
}

}  // namespace

Box voxel_centre_hull(const Box& box, double dx) {
  Box hull = box;
  for (int a = 0; a < 3; ++a) {
    hull.lo[a] += 0.5 * dx;
    hull.hi[a] -= 0.5 * dx;
  }
  return hull;
}

SurfaceEstimate union_surface_area_monte_carlo(const std::vector<Sphere>& spheres, const Box& clip,
                                               std::int64_t samples_per_sphere, std::uint64_t seed) {
  const auto neighbours = overlapping_neighbours(spheres);
  SurfaceEstimate est;
  double variance = 0;
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const Sphere& s = spheres[i];
    std::mt19937_64 rng(seed ^ (0x9E3779B97F4A7C15ULL * (i + 1)));  // one stream per sphere: order-independent
    std::uniform_real_distribution<double> u(-1.0, 1.0), phi(0.0, 2.0 * std::numbers::pi);
    std::int64_t hits = 0;
    for (std::int64_t n = 0; n < samples_per_sphere; ++n) {
      // uniform on the sphere: z uniform in [-1, 1] (Archimedes), azimuth uniform
      const double cz = u(rng), a = phi(rng), rho = std::sqrt(1.0 - cz * cz);
      const double x = s.x + s.r * rho * std::cos(a), y = s.y + s.r * rho * std::sin(a), z = s.z + s.r * cz;
      if (!in_box(clip, x, y, z)) continue;
      bool covered = false;
      for (std::size_t j : neighbours[i]) {
        const Sphere& o = spheres[j];
        const double dx = x - o.x, dy = y - o.y, dz = z - o.z;
        if (dx * dx + dy * dy + dz * dz < o.r * o.r) {
          covered = true;
          break;
        }
      }
      hits += !covered;
    }
    const double full = 4.0 * std::numbers::pi * s.r * s.r;
    const double p = static_cast<double>(hits) / static_cast<double>(samples_per_sphere);
    est.area += full * p;
    variance += full * full * p * (1.0 - p) / static_cast<double>(samples_per_sphere);
  }
  est.std_error = std::sqrt(variance);
  est.elements = samples_per_sphere * static_cast<std::int64_t>(spheres.size());
  return est;
}

}  // namespace shearperm::voxel
