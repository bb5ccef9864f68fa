#include "voxel/pore_clusters.hpp"

namespace shearperm::voxel {

double porosity(const Image& image) {
  std::size_t pores = 0;
  for (std::uint8_t v : image.data) pores += v == kPore;
  return image.data.empty() ? 0.0 : static_cast<double>(pores) / static_cast<double>(image.data.size());
}

namespace {

/// A run of pore voxels along x in one row (row = j + ny·k): [begin, end).
struct Run {
  std::int64_t begin, end;
};

/// Union-find over runs, linking the larger root under the smaller: every root is the first run of
/// its cluster in scan order, so ids come out in scan order (as a flood fill in scan order gives).
std::int64_t find_root(std::vector<std::int64_t>& parent, std::int64_t a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}
void unite(std::vector<std::int64_t>& parent, std::int64_t a, std::int64_t b) {
  a = find_root(parent, a);
  b = find_root(parent, b);
  if (a < b) parent[b] = a;
  else if (b < a) parent[a] = b;
}

/// Unites the overlapping runs of two rows (6-connectivity: they share at least one x).
void unite_rows(std::vector<std::int64_t>& parent, const std::vector<Run>& runs, std::int64_t a, std::int64_t a_end,
                std::int64_t b, std::int64_t b_end) {
  while (a < a_end && b < b_end) {
    if (runs[a].begin < runs[b].end && runs[b].begin < runs[a].end) unite(parent, a, b);
    if (runs[a].end < runs[b].end) ++a;
    else ++b;
  }
}

}  // namespace

// Two passes over runs instead of a voxel flood fill: porous images have few runs per row, so the
// union-find touches far fewer elements than there are voxels (Hoshen-Kopelman on runs).
PoreClusters label_pore_clusters(const Image& image) {
  const VoxelGrid& g = image.grid;
  const std::int64_t nx = g.n[0], ny = g.n[1], nz = g.n[2], rows = ny * nz;
  std::vector<Run> runs;
  std::vector<std::int64_t> row_start(static_cast<std::size_t>(rows + 1), 0);
  for (std::int64_t r = 0; r < rows; ++r) {
    row_start[r] = static_cast<std::int64_t>(runs.size());
    const std::uint8_t* row = &image.data[static_cast<std::size_t>(r * nx)];
    for (std::int64_t i = 0; i < nx;) {
      if (row[i] != kPore) { ++i; continue; }
      const std::int64_t begin = i;
      while (i < nx && row[i] == kPore) ++i;
      runs.push_back(Run{begin, i});
    }
  }
  row_start[rows] = static_cast<std::int64_t>(runs.size());

  std::vector<std::int64_t> parent(runs.size());
  for (std::size_t a = 0; a < runs.size(); ++a) parent[a] = static_cast<std::int64_t>(a);
  for (std::int64_t r = 0; r < rows; ++r) {
    const std::int64_t j = r % ny;
    if (j > 0) unite_rows(parent, runs, row_start[r], row_start[r + 1], row_start[r - 1], row_start[r]);
    if (r >= ny) unite_rows(parent, runs, row_start[r], row_start[r + 1], row_start[r - ny], row_start[r - ny + 1]);
  }

  PoreClusters c;
  c.label.assign(image.data.size(), -1);
  std::vector<std::int32_t> id(runs.size(), -1);
  for (std::int64_t r = 0; r < rows; ++r)
    for (std::int64_t a = row_start[r]; a < row_start[r + 1]; ++a) {
      const std::int64_t root = find_root(parent, a);
      if (root == a) {
        id[a] = static_cast<std::int32_t>(c.size.size());
        c.size.push_back(0);
      } else {
        id[a] = id[root];
      }
      c.size[static_cast<std::size_t>(id[a])] += runs[a].end - runs[a].begin;
      std::int32_t* out = &c.label[static_cast<std::size_t>(r * nx)];
      for (std::int64_t i = runs[a].begin; i < runs[a].end; ++i) out[i] = id[a];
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
