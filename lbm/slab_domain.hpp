#pragma once
// An image split over ranks into slabs of whole layers along the flow axis, and one rank's part of
// the lattice: its own fluid nodes plus halo copies of the neighbouring ranks' nodes one layer
// beyond each of its faces (D3Q19 links reach one layer), and the lists of populations to trade
// with each neighbour (FluidDomain::peers). The arithmetic at every node is the one-rank solver's;
// only the order of the global sums differs.
#include <array>
#include <cstdint>
#include <vector>

#include "lbm/fluid_domain.hpp"

namespace shearperm::lbm {

/// One rank's slab: layers [first, last) along `axis` of an image of `whole` voxels.
struct Slab {
  int axis = 0;
  std::array<std::int64_t, 3> whole{0, 0, 0};
  std::int64_t first = 0, last = 0;
  int rank = 0, ranks = 1;
  bool wraps = false;  // the domain is periodic along `axis` (the first and last slabs are neighbours)
  /// The whole image as one rank's slab along `axis`.
  static Slab whole_image(const std::array<std::int64_t, 3>& n, int axis) {
    Slab s;
    s.axis = axis, s.whole = n, s.last = n[axis];
    return s;
  }
  std::int64_t layers() const { return last - first; }
  bool has_halo_below() const { return ranks > 1 && (first > 0 || wraps); }
  bool has_halo_above() const { return ranks > 1 && (last < whole[axis] || wraps); }
  int rank_below() const { return (rank + ranks - 1) % ranks; }
  int rank_above() const { return (rank + 1) % ranks; }
  /// The owned layers' dimensions (x fastest).
  std::array<std::int64_t, 3> owned_dimensions() const {
    std::array<std::int64_t, 3> n = whole;
    n[axis] = layers();
    return n;
  }
};

/// The boundaries (ranks + 1 layer indices, from 0 to per_layer.size()) of `ranks` contiguous
/// slabs whose sums of `per_layer` (fluid voxels per layer) are as even as whole layers allow.
/// Throws std::invalid_argument when there are fewer layers than ranks or a slab would hold no
/// fluid voxel.
std::vector<std::int64_t> balanced_slabs(const std::vector<std::int64_t>& per_layer, int ranks);

/// The pore (zero) voxels of each layer along `axis` of an x-fastest image of dimensions `n`:
/// balanced_slabs' input.
std::vector<std::int64_t> pores_per_layer(const std::array<std::int64_t, 3>& n, const std::vector<std::uint8_t>& mask, int axis);

/// Rank `rank`'s slab of `ranks` along `axis` of an image of `n` voxels whose mask every rank holds:
/// the boundaries of balanced_slabs(pores_per_layer(n, mask, axis), ranks). Throws as balanced_slabs.
Slab balanced_slab(const std::array<std::int64_t, 3>& n, const std::vector<std::uint8_t>& mask, int axis, int rank, int ranks);

/// The voxels of `slab`'s layers of the whole x-fastest image `mask` (its Slab::owned_dimensions()).
std::vector<std::uint8_t> slab_layers(const Slab& slab, const std::vector<std::uint8_t>& mask);

/// Rank `slab.rank`'s lattice from `mask` (non-zero = solid, x fastest): the owned layers with,
/// where Slab::has_halo_below / has_halo_above, one layer of the neighbour's mask before / after
/// them. Lateral axes wrap where `periodic` says; `open_axis` (the slab axis or -1) has pressure
/// faces, which only the first and last slabs hold. Throws std::invalid_argument when the mask's
/// size disagrees with the slab.
FluidDomain build_slab_domain(const Slab& slab, const std::vector<std::uint8_t>& mask, const std::array<bool, 3>& periodic, int open_axis);

}  // namespace shearperm::lbm
