#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "core/error.hpp"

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

namespace {

/// The balls binned on a coarse grid over the box (each ball in every bin its bounding box meets),
/// so that a point tests only the balls of its own bin.
struct BallBins {
  Box box;
  std::array<int, 3> n{1, 1, 1};
  std::array<double, 3> size{};
  std::vector<std::vector<std::size_t>> bins;

  BallBins(const std::vector<Sphere>& s, const Box& b) : box(b) {
    double r_max = 0;
    for (const Sphere& ball : s) r_max = std::max(r_max, ball.r);
    for (int a = 0; a < 3; ++a) {
      n[a] = std::clamp(static_cast<int>(b.length(a) / std::max(2 * r_max, 1e-300)), 1, 64);
      size[a] = b.length(a) / n[a];
    }
    bins.resize(static_cast<std::size_t>(n[0]) * n[1] * n[2]);
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double c[3] = {s[i].x, s[i].y, s[i].z};
      int lo[3], hi[3];
      for (int a = 0; a < 3; ++a) lo[a] = bin_of(a, c[a] - s[i].r), hi[a] = bin_of(a, c[a] + s[i].r);
      for (int z = lo[2]; z <= hi[2]; ++z)
        for (int y = lo[1]; y <= hi[1]; ++y)
          for (int x = lo[0]; x <= hi[0]; ++x) bins[index(x, y, z)].push_back(i);
    }
  }
  int bin_of(int a, double v) const { return std::clamp(static_cast<int>(std::floor((v - box.lo[a]) / size[a])), 0, n[a] - 1); }
  std::size_t index(int x, int y, int z) const { return static_cast<std::size_t>(x + n[0] * (y + n[1] * z)); }
  const std::vector<std::size_t>& at(double x, double y, double z) const { return bins[index(bin_of(0, x), bin_of(1, y), bin_of(2, z))]; }
};

}  // namespace

VolumeEstimate union_volume_monte_carlo(const std::vector<Sphere>& spheres, const Box& clip, int strata_per_axis, std::uint64_t seed) {
  if (strata_per_axis < 1) throw InputError("union volume: strata_per_axis < 1", "give at least one stratum per axis");
  if (!(clip.volume() > 0)) throw InputError("union volume: the box has no volume", "give a box with hi > lo on every axis");
  const BallBins bins(spheres, clip);
  const int m = strata_per_axis;
  std::int64_t inside = 0;
  for (int k = 0; k < m; ++k) {
    std::mt19937_64 rng(seed ^ (0xD1B54A32D192ED03ULL * static_cast<std::uint64_t>(k + 1)));  // one stream per layer
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) {
        const double x = clip.lo[0] + (i + u(rng)) * clip.length(0) / m, y = clip.lo[1] + (j + u(rng)) * clip.length(1) / m,
                     z = clip.lo[2] + (k + u(rng)) * clip.length(2) / m;
        for (std::size_t b : bins.at(x, y, z)) {
          const Sphere& s = spheres[b];
          const double dx = x - s.x, dy = y - s.y, dz = z - s.z;
          if (dx * dx + dy * dy + dz * dz < s.r * s.r) {
            ++inside;
            break;
          }
        }
      }
  }
  VolumeEstimate est;
  est.samples = static_cast<std::int64_t>(m) * m * m;
  const double p = static_cast<double>(inside) / static_cast<double>(est.samples);
  est.volume = p * clip.volume();
  est.std_error = std::sqrt(p * (1 - p) / static_cast<double>(est.samples)) * clip.volume();
  return est;
}

SpherePoreMeasures sphere_pore_measures(const std::vector<Sphere>& spheres, const Box& clip, std::int64_t samples_per_sphere,
                                        int strata_per_axis, std::uint64_t seed) {
  const SurfaceEstimate area = union_surface_area_monte_carlo(spheres, clip, samples_per_sphere, seed);
  const VolumeEstimate solid = union_volume_monte_carlo(spheres, clip, strata_per_axis, seed + 1);
  SpherePoreMeasures m;
  m.pore_volume = clip.volume() - solid.volume;
  m.porosity = m.pore_volume / clip.volume();
  m.porosity_std_error = solid.std_error / clip.volume();
  m.surface_area = area.area, m.surface_area_std_error = area.std_error;
  if (m.pore_volume > 0) {
    m.surface_to_pore_volume = area.area / m.pore_volume;
    // independent estimates: relative errors add in quadrature
    const double area_rel = area.area > 0 ? area.std_error / area.area : 0.0;
    m.surface_to_pore_volume_std_error = m.surface_to_pore_volume * std::hypot(area_rel, solid.std_error / m.pore_volume);
  }
  return m;
}

nlohmann::json to_json(const SpherePoreMeasures& m) {
  return {{"porosity", m.porosity},
          {"porosity_std_error", m.porosity_std_error},
          {"surface_area", m.surface_area},
          {"surface_area_std_error", m.surface_area_std_error},
          {"pore_volume", m.pore_volume},
          {"surface_to_pore_volume", m.surface_to_pore_volume},
          {"surface_to_pore_volume_std_error", m.surface_to_pore_volume_std_error}};
}

}  // namespace shearperm::voxel
