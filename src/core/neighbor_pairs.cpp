#include "core/neighbor_pairs.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include <omp.h>

namespace shearperm {
namespace {

struct Grid {
  Eigen::Vector3d origin;
  std::array<int, 3> n{1, 1, 1};
  Eigen::Vector3d size;
  std::array<bool, 3> wraps{false, false, false};
  int index(const std::array<int, 3>& c) const { return c[0] + n[0] * (c[1] + n[1] * c[2]); }
  std::array<int, 3> cell_of(const Eigen::Vector3d& x) const {
    std::array<int, 3> c{};
    for (int a = 0; a < 3; ++a) c[a] = std::clamp(static_cast<int>(std::floor((x[a] - origin[a]) / size[a])), 0, n[a] - 1);
    return c;
  }
};

Grid make_grid(const std::vector<Eigen::Vector3d>& position, const PeriodicBox& box, double range) {
  Grid g;
  Eigen::Vector3d lo = box.lo, hi = box.hi;
  for (int a = 0; a < 3; ++a)
    if (!box.periodic[a] && !position.empty()) {  // free axis: the particles' own extent
      lo[a] = hi[a] = position[0][a];
      for (const Eigen::Vector3d& x : position) lo[a] = std::min(lo[a], x[a]), hi[a] = std::max(hi[a], x[a]);
      hi[a] += 1e-12 * std::max(1.0, std::abs(hi[a]));
    }
  g.origin = lo;
  for (int a = 0; a < 3; ++a) {
    const double extent = std::max(hi[a] - lo[a], range);
    // at most ~2 million cells in all keeps the grid small for sparse scenes
    g.n[a] = std::clamp(static_cast<int>(std::floor(extent / range)), 1, 128);
    g.size[a] = extent / g.n[a];
    g.wraps[a] = box.periodic[a] && g.n[a] >= 3;  // fewer cells: every cell is a neighbour anyway
  }
  return g;
}

/// The distinct cells around `c` (fewer than 27 where an axis has fewer than 3 cells).
std::vector<int> neighbour_cells(const Grid& g, const std::array<int, 3>& c) {
  std::vector<int> out;
  std::array<std::vector<int>, 3> along;
  for (int a = 0; a < 3; ++a) {
    std::set<int> s;
    for (int d = -1; d <= 1; ++d) {
      int k = c[a] + d;
      if (g.wraps[a]) k = (k + g.n[a]) % g.n[a];
      if (k >= 0 && k < g.n[a]) s.insert(k);
    }
    along[a].assign(s.begin(), s.end());
  }
  for (int z : along[2])
    for (int y : along[1])
      for (int x : along[0]) out.push_back(g.index({x, y, z}));
  return out;
}

}  // namespace

std::vector<PairIndex> build_pairs(const std::vector<Eigen::Vector3d>& position, const std::vector<double>& radius, const PeriodicBox& box,
                                   double skin) {
  const auto n = static_cast<std::int32_t>(position.size());
  if (n == 0) return {};
  const double r_max = *std::max_element(radius.begin(), radius.end());
  const Grid g = make_grid(position, box, 2 * r_max + skin);
  const int cells = g.n[0] * g.n[1] * g.n[2];
  // counting sort of the particles by cell
  std::vector<int> cell_of(static_cast<std::size_t>(n)), start(static_cast<std::size_t>(cells) + 1, 0);
  for (std::int32_t p = 0; p < n; ++p) ++start[static_cast<std::size_t>(cell_of[p] = g.index(g.cell_of(position[p]))) + 1];
  for (int c = 0; c < cells; ++c) start[c + 1] += start[c];
  std::vector<std::int32_t> sorted(static_cast<std::size_t>(n));
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (std::int32_t p = 0; p < n; ++p) sorted[static_cast<std::size_t>(fill[cell_of[p]]++)] = p;

  // the neighbour cells of every occupied cell, once (std::set inside: not in the parallel loop)
  std::vector<std::vector<int>> around(static_cast<std::size_t>(cells));
  for (std::int32_t i = 0; i < n; ++i) {
    auto& cells_i = around[static_cast<std::size_t>(cell_of[i])];
    if (cells_i.empty()) cells_i = neighbour_cells(g, g.cell_of(position[i]));
  }
  // each thread lists the pairs of a contiguous range of i, each i's partners sorted: the threads'
  // lists joined in order are sorted by (i, j), the same list for any thread count
  const int threads = n >= kParallelPairsMin ? omp_get_max_threads() : 1;
  std::vector<std::vector<PairIndex>> part(static_cast<std::size_t>(threads));
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    std::vector<PairIndex>& mine = part[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(static)
    for (std::int32_t i = 0; i < n; ++i) {
      const std::size_t first = mine.size();
      for (int c : around[static_cast<std::size_t>(cell_of[i])])
        for (int s = start[c]; s < start[c + 1]; ++s) {
          const std::int32_t j = sorted[static_cast<std::size_t>(s)];
          if (j <= i) continue;
          const double reach = radius[i] + radius[j] + skin;
          // positions are wrapped: one compare per axis (the same image as minimum_image here)
          if (box.minimum_image_wrapped(position[j] - position[i]).squaredNorm() < reach * reach) mine.push_back({i, j});
        }
      std::sort(mine.begin() + static_cast<std::ptrdiff_t>(first), mine.end());
    }
  }
  std::vector<PairIndex> pairs;
  std::size_t total = 0;
  for (const auto& v : part) total += v.size();
  pairs.reserve(total);
  for (const auto& v : part) pairs.insert(pairs.end(), v.begin(), v.end());
  return pairs;
}

}  // namespace shearperm
