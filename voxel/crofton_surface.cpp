#include "voxel/crofton_surface.hpp"

#include <cmath>

namespace shearperm::voxel {

const std::array<CroftonDirection, 13>& crofton_directions() {
  // Voronoi areas of the 26 lattice directions on the unit sphere (fractions of 4π), Legland et al. 2007
  constexpr double axis = 2 * 0.04577789120476, face = 2 * 0.03698062787608, cube = 2 * 0.03519563978232;
  static const std::array<CroftonDirection, 13> dirs{{
      {{1, 0, 0}, axis}, {{0, 1, 0}, axis}, {{0, 0, 1}, axis},
      {{1, 1, 0}, face}, {{1, -1, 0}, face}, {{1, 0, 1}, face}, {{1, 0, -1}, face}, {{0, 1, 1}, face}, {{0, 1, -1}, face},
      {{1, 1, 1}, cube}, {{1, 1, -1}, cube}, {{1, -1, 1}, cube}, {{1, -1, -1}, cube},
  }};
  return dirs;
}

std::array<std::int64_t, 13> count_transitions(const Image& image) {
  const VoxelGrid& g = image.grid;
  std::array<std::int64_t, 13> counts{};
  const auto& dirs = crofton_directions();
  for (std::size_t d = 0; d < dirs.size(); ++d) {
    const auto& s = dirs[d].step;
    const std::int64_t offset = s[0] + g.n[0] * (s[1] + g.n[1] * s[2]);
    // voxel ranges for which both ends of the step lie in the image
    std::int64_t lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = s[a] < 0 ? -s[a] : 0;
      hi[a] = g.n[a] - (s[a] > 0 ? s[a] : 0);
    }
    std::int64_t n = 0;
#pragma omp parallel for reduction(+ : n) schedule(static)
    for (std::int64_t k = lo[2]; k < hi[2]; ++k)
      for (std::int64_t j = lo[1]; j < hi[1]; ++j) {
        const std::uint8_t* p = &image.data[g.index(0, j, k)];
        const std::uint8_t* q = p + offset;
        std::uint32_t row = 0;  // values are 0 or 255: (p ^ q) & 1 is the transition; narrow sums vectorize
        for (std::int64_t i = lo[0]; i < hi[0]; ++i) row += static_cast<std::uint32_t>((p[i] ^ q[i]) & 1u);
        n += row;
      }
    counts[d] = n;
  }
  return counts;
}

double crofton_surface_area(const Image& image) {
  const auto counts = count_transitions(image);
  const auto& dirs = crofton_directions();
  double area_voxels = 0;  // in units of dx²
  for (std::size_t d = 0; d < dirs.size(); ++d) {
    const auto& s = dirs[d].step;
    const double length = std::sqrt(static_cast<double>(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]));
    area_voxels += 2.0 * dirs[d].weight * static_cast<double>(counts[d]) / length;
  }
  return area_voxels * image.grid.dx * image.grid.dx;
}

CroftonRegion crofton_region(const Image& image) {
  const VoxelGrid& g = image.grid;
  // weight of index i along an axis of n voxels when that axis is shrunk: the trapezoid rule
  const auto edge_weight = [](std::int64_t i, std::int64_t n) { return 1.0 - 0.5 * (i == 0) - 0.5 * (i == n - 1); };
  // pore[m]: Σ over pore voxels of Π_{a in m} w_a, for every subset m (bit a) of shrunk axes
  std::array<double, 8> pore{};
  for (std::int64_t k = 0; k < g.n[2]; ++k)
    for (std::int64_t j = 0; j < g.n[1]; ++j) {
      const double wy = edge_weight(j, g.n[1]), wz = edge_weight(k, g.n[2]);
      const std::uint8_t* row = &image.data[g.index(0, j, k)];
      double inner = 0, ends = 0;  // Σ over the row's pore voxels of 1 and of w_x
      for (std::int64_t i = 0; i < g.n[0]; ++i)
        if (row[i] == kPore) inner += 1, ends += edge_weight(i, g.n[0]);
      for (int m = 0; m < 8; ++m) pore[m] += ((m & 1) ? ends : inner) * ((m & 2) ? wy : 1.0) * ((m & 4) ? wz : 1.0);
    }
  CroftonRegion region;
  const double v = g.voxel_volume();
  for (const CroftonDirection& d : crofton_directions()) {
    int m = 0;
    double cells = 1;  // |R_d| in voxels
    for (int a = 0; a < 3; ++a) {
      const bool shrunk = d.step[a] != 0;
      m |= shrunk << a;
      cells *= static_cast<double>(g.n[a] - (shrunk ? 1 : 0));
    }
    region.volume += d.weight * cells * v;
    region.pore_volume += d.weight * pore[m] * v;
  }
  return region;
}

}  // namespace shearperm::voxel
