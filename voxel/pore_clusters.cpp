#include "voxel/pore_clusters.hpp"

namespace shearperm::voxel {

double porosity(const Image& image) {
  std::size_t pores = 0;
  for (std::uint8_t v : image.data) pores += v == kPore;
  return image.data.empty() ? 0.0 : static_cast<double>(pores) / static_cast<double>(image.data.size());
}

PoreClusters label_pore_clusters(const Image& image) {
  const VoxelGrid& g = image.grid;
  const std::int64_t nx = g.n[0], ny = g.n[1], nz = g.n[2], plane = nx * ny;
  PoreClusters c;
  c.label.assign(image.data.size(), -1);
  std::vector<std::int64_t> queue;
  for (std::int64_t start = 0; start < static_cast<std::int64_t>(image.data.size()); ++start) {
    if (image.data[start] != kPore || c.label[start] >= 0) continue;
    const auto id = static_cast<std::int32_t>(c.size.size());
    std::int64_t members = 0;
    queue.assign(1, start);
    c.label[start] = id;
    while (!queue.empty()) {
      const std::int64_t v = queue.back();
      queue.pop_back();
      ++members;
      const std::int64_t i = v % nx, j = (v / nx) % ny, k = v / plane;
      const auto visit = [&](bool ok, std::int64_t w) {
        if (ok && image.data[w] == kPore && c.label[w] < 0) {
          c.label[w] = id;
          queue.push_back(w);
        }
      };
      visit(i > 0, v - 1);
      visit(i + 1 < nx, v + 1);
      visit(j > 0, v - nx);
      visit(j + 1 < ny, v + nx);
      visit(k > 0, v - plane);
      visit(k + 1 < nz, v + plane);
    }
    c.size.push_back(members);
  }
  return c;
}

double percolating_porosity(const Image& image, const PoreClusters& clusters, int axis) {
  const VoxelGrid& g = image.grid;
  std::vector<std::uint8_t> touches(clusters.count(), 0);  // bit 0: low face, bit 1: high face
  const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  for (std::int64_t v = 0; v < g.n[a2]; ++v)
    for (std::int64_t u = 0; u < g.n[a1]; ++u)
      for (int side = 0; side < 2; ++side) {
        std::int64_t idx[3];
        idx[axis] = side == 0 ? 0 : g.n[axis] - 1;
        idx[a1] = u;
        idx[a2] = v;
        const std::int32_t id = clusters.label[g.index(idx[0], idx[1], idx[2])];
        if (id >= 0) touches[static_cast<std::size_t>(id)] |= static_cast<std::uint8_t>(1 << side);
      }
  std::int64_t percolating = 0;
  for (std::size_t id = 0; id < clusters.count(); ++id)
    if (touches[id] == 3) percolating += clusters.size[id];
  return static_cast<double>(percolating) / static_cast<double>(image.data.size());
}

}  // namespace shearperm::voxel
