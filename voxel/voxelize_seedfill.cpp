#include "voxel/voxelize_seedfill.hpp"

#include <cstdint>

#include "voxel/voxel_centre_rule.hpp"

namespace shearperm::voxel {
namespace {

/// One sphere's fill, confined to its clipped bounding box (local indices, x fastest).
class SphereFill {
public:
  SphereFill(const CentreRule& rule, const Sphere& s, const IndexRange (&range)[3]) : rule_(rule), s_(s) {
    for (int a = 0; a < 3; ++a) {
      lo_[a] = range[a].lo;
      n_[a] = range[a].hi - range[a].lo + 1;
    }
  }

  void run(Image& image, std::vector<std::uint8_t>& visited, std::vector<std::size_t>& stack) {
    visited.assign(static_cast<std::size_t>(n_[0] * n_[1] * n_[2]), 0);
    stack.clear();
    std::int64_t seed[3];
    for (int a = 0; a < 3; ++a) seed[a] = rule_.closest(a, a == 0 ? s_.x : a == 1 ? s_.y : s_.z, IndexRange{lo_[a], lo_[a] + n_[a] - 1}) - lo_[a];
    try_push(seed[0], seed[1], seed[2], visited, stack);
    const VoxelGrid& g = image.grid;
    while (!stack.empty()) {
      const std::size_t local = stack.back();
      stack.pop_back();
      const std::int64_t i = local % n_[0], j = (local / n_[0]) % n_[1], k = local / (n_[0] * n_[1]);
      image.data[g.index(i + lo_[0], j + lo_[1], k + lo_[2])] = kSolid;
      // the six face neighbours: west, east, south, north, lower, upper (Algorithm 1)
      try_push(i - 1, j, k, visited, stack);
      try_push(i + 1, j, k, visited, stack);
      try_push(i, j - 1, k, visited, stack);
      try_push(i, j + 1, k, visited, stack);
      try_push(i, j, k - 1, visited, stack);
      try_push(i, j, k + 1, visited, stack);
    }
  }

private:
  void try_push(std::int64_t i, std::int64_t j, std::int64_t k, std::vector<std::uint8_t>& visited,
                std::vector<std::size_t>& stack) const {
    if (i < 0 || j < 0 || k < 0 || i >= n_[0] || j >= n_[1] || k >= n_[2]) return;
    const auto local = static_cast<std::size_t>(i + n_[0] * (j + n_[1] * k));
    if (visited[local]) return;
    visited[local] = 1;  // marked once whether inside or not: each voxel is tested once per sphere
    if (rule_.inside(i + lo_[0], j + lo_[1], k + lo_[2], s_)) stack.push_back(local);
  }

  const CentreRule& rule_;
  Sphere s_;
  std::int64_t lo_[3]{}, n_[3]{};
};

}  // namespace

void voxelize_seedfill(const std::vector<Sphere>& spheres, Image& image) {
  const CentreRule rule(image.grid);
  std::vector<std::uint8_t> visited;
  std::vector<std::size_t> stack;
  for (const Sphere& s : spheres) {
    const IndexRange range[3] = {rule.candidates(0, s.x, s.r), rule.candidates(1, s.y, s.r), rule.candidates(2, s.z, s.r)};
    if (range[0].empty() || range[1].empty() || range[2].empty()) continue;
    SphereFill(rule, s, range).run(image, visited, stack);
  }
}

}  // namespace shearperm::voxel
