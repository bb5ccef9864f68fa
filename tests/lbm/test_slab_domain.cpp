// The slab decomposition without MPI: the balanced split of the layers, and the halo lists of two
// neighbouring ranks built side by side from one image (what one rank sends must be what the
// other receives, link for link), and a one-rank slab that is exactly the whole-image domain.
#include <gtest/gtest.h>

#include "lbm/d3q19.hpp"
#include "lbm/slab_domain.hpp"

using namespace shearperm::lbm;

TEST(BalancedSlabs, SplitsTheFluidEvenlyOverWholeLayers) {
  EXPECT_EQ(balanced_slabs({5, 5, 5, 5}, 2), (std::vector<std::int64_t>{0, 2, 4}));
  EXPECT_EQ(balanced_slabs({5, 5, 5, 5}, 4), (std::vector<std::int64_t>{0, 1, 2, 3, 4}));
  // the fluid sits in the last layers: the first slab takes the empty layers and the first fluid
  EXPECT_EQ(balanced_slabs({0, 0, 0, 6, 6, 6}, 3), (std::vector<std::int64_t>{0, 4, 5, 6}));
  EXPECT_EQ(balanced_slabs({7}, 1), (std::vector<std::int64_t>{0, 1}));
}

TEST(BalancedSlabs, RefusesRanksWithoutLayersOrWithoutFluid) {
  EXPECT_THROW(balanced_slabs({1, 1}, 3), std::invalid_argument);
  EXPECT_THROW(balanced_slabs({4, 0, 0, 0}, 2), std::invalid_argument);
}

namespace {
/// Layers [first, last) of an x-fastest n-image along `axis`, wrapped modulo n[axis].
std::vector<std::uint8_t> cut(const std::array<std::int64_t, 3>& n, const std::vector<std::uint8_t>& m, int axis, std::int64_t first,
                              std::int64_t last) {
  std::vector<std::uint8_t> out;
  std::array<std::int64_t, 3> lo{0, 0, 0}, hi = n;
  lo[axis] = first, hi[axis] = last;
  for (std::int64_t k = lo[2]; k < hi[2]; ++k)
    for (std::int64_t j = lo[1]; j < hi[1]; ++j)
      for (std::int64_t i = lo[0]; i < hi[0]; ++i) {
        std::int64_t x[3] = {i, j, k};
        x[axis] = (x[axis] + n[axis]) % n[axis];
        out.push_back(m[static_cast<std::size_t>(x[0] + n[0] * (x[1] + n[1] * x[2]))]);
      }
  return out;
}

std::vector<std::uint8_t> holes(const std::array<std::int64_t, 3>& n) {
  std::vector<std::uint8_t> m(static_cast<std::size_t>(n[0] * n[1] * n[2]), 0);
  for (std::size_t v = 0; v < m.size(); v += 7) m[v] = 255;  // scattered solid voxels
  return m;
}
}  // namespace

TEST(SlabDomain, NeighboursTradeTheSameLinks) {
  const std::array<std::int64_t, 3> n{6, 5, 8};
  const std::vector<std::uint8_t> m = holes(n);
  for (const bool wraps : {false, true}) {
    Slab s0, s1;
    s0.axis = s1.axis = 2, s0.whole = s1.whole = n, s0.ranks = s1.ranks = 2, s0.wraps = s1.wraps = wraps;
    s0.rank = 0, s0.first = 0, s0.last = 3;
    s1.rank = 1, s1.first = 3, s1.last = 8;
    const std::array<bool, 3> periodic{true, true, wraps};
    const FluidDomain d0 = build_slab_domain(s0, cut(n, m, 2, wraps ? -1 : 0, 4), periodic, wraps ? -1 : 2);
    const FluidDomain d1 = build_slab_domain(s1, cut(n, m, 2, 2, wraps ? 9 : 8), periodic, wraps ? -1 : 2);
    ASSERT_EQ(d0.peers.size(), 1u);
    ASSERT_EQ(d1.peers.size(), 1u);
    EXPECT_EQ(d0.peers[0].owned_slots.size(), d1.peers[0].halo_slots.size());
    EXPECT_EQ(d1.peers[0].owned_slots.size(), d0.peers[0].halo_slots.size());
    // per crossing face, the links with c·axis = ±1 between two fluid voxels: 5 of the 19
    // directions; wrapping doubles the faces
    std::size_t crossing = 0;
    auto fluid = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
      return m[static_cast<std::size_t>((i + n[0]) % n[0] + n[0] * ((j + n[1]) % n[1] + n[1] * ((k + n[2]) % n[2])))] == 0;
    };
    for (std::int64_t k : wraps ? std::vector<std::int64_t>{2, 7} : std::vector<std::int64_t>{2})
      for (std::int64_t j = 0; j < n[1]; ++j)
        for (std::int64_t i = 0; i < n[0]; ++i)
          for (int q = 1; q < kQ; ++q)
            if (kC[q][2] == 1 && fluid(i, j, k) && fluid(i + kC[q][0], j + kC[q][1], k + 1)) ++crossing;
    EXPECT_EQ(d0.peers[0].owned_slots.size(), crossing) << "wraps " << wraps;
    EXPECT_EQ(d0.updated + d1.updated, static_cast<std::size_t>(std::count(m.begin(), m.end(), 0)));
  }
}

TEST(SlabDomain, OneRankIsTheWholeImage) {
  const std::array<std::int64_t, 3> n{6, 5, 8};
  const std::vector<std::uint8_t> m = holes(n);
  const FluidDomain slab = build_slab_domain(Slab::whole_image(n, 0), m, {false, true, true}, 0);
  const FluidDomain whole = build_fluid_domain(n, m, {false, true, true}, 0);
  EXPECT_EQ(slab.upstream, whole.upstream);
  EXPECT_EQ(slab.voxel_of_node, whole.voxel_of_node);
  EXPECT_EQ(slab.open_links.size(), whole.open_links.size());
  EXPECT_TRUE(slab.peers.empty());
  EXPECT_EQ(slab.updated, whole.nodes());
}
