#pragma once
// The fluid nodes of a binary image and their streaming neighbours (indirect addressing: only
// fluid nodes are stored, so a 0.34-porosity cell costs a third of the full lattice). The LBM knows
// images, not spheres: the input is a plain solid mask (docs/architecture.md: lbm depends on core only).
#include <array>
#include <cstdint>
#include <vector>

namespace shearperm::lbm {

/// A link that streams in from outside the image across an open face (inlet or outlet of
/// `--bc pressure`): population q of `node` comes from the ghost node beyond the face, whose state is
/// built from `reference`, the fluid node on the face at the ghost's lateral position.
struct OpenLink {
  std::int32_t node;
  std::int32_t reference;
  std::uint8_t q;
  std::uint8_t side;  // 0: low face (inlet), 1: high face (outlet)
};

/// The halo populations one rank shares with one other (a domain-decomposed run, slab_domain.hpp):
/// before an odd step of the AA pattern the values at `owned_slots` go to the peer's `halo_slots`
/// (the populations its boundary nodes stream in from ours), before an even step the peer's
/// `halo_slots` come back into our `owned_slots` (what its nodes streamed into ours). A slot is
/// q·nodes() + node; both ranks list the links in the same order (by global voxel, then q).
struct HaloPeer {
  int rank = 0;
  std::vector<std::uint32_t> owned_slots;  // ours, sent before odd steps, received before even ones
  std::vector<std::uint32_t> halo_slots;   // our copies of the peer's, the other way round
};

struct FluidDomain {
  std::array<std::int64_t, 3> n{0, 0, 0};       // image dimensions, x fastest
  std::array<bool, 3> periodic{false, false, false};
  int open_axis = -1;                           // axis whose two faces are open (pressure), or -1
  std::vector<OpenLink> open_links;             // their upstream entries stay -1 in `upstream`
  std::vector<std::int64_t> voxel_of_node;      // fluid node -> voxel index
  std::vector<std::int32_t> upstream;           // [q * nodes + node]: the node at x - c_q, or -1 (wall)
  // one rank's part of a decomposed image (slab_domain.hpp); for a whole image: updated = nodes(),
  // whole = n, split_axis = -1. Nodes [0, interior) read no halo, [interior, updated) do, and
  // [updated, nodes()) are halo copies of other ranks' nodes, never updated here.
  std::size_t updated = 0, interior = 0;
  std::array<std::int64_t, 3> whole{0, 0, 0};   // the whole image's dimensions
  int split_axis = -1;
  std::int64_t first_layer = 0;                 // global index of local layer 0 along split_axis
  std::vector<HaloPeer> peers;
  std::size_t nodes() const { return voxel_of_node.size(); }
  /// Voxels of the whole image (the superficial velocity's denominator).
  std::size_t voxels() const { return static_cast<std::size_t>(whole[0] * whole[1] * whole[2]); }
  /// Coordinates of a node in the whole image.
  std::array<std::int64_t, 3> global_position(std::size_t node) const {
    const std::int64_t v = voxel_of_node[node];
    std::array<std::int64_t, 3> x{v % n[0], (v / n[0]) % n[1], v / (n[0] * n[1])};
    if (split_axis >= 0) x[split_axis] += first_layer;
    return x;
  }
};

/// Builds the domain from `solid` (non-zero = solid, x fastest, n[0]·n[1]·n[2] values). Along a
/// non-periodic axis the outside of the image is wall (no-slip by half-way bounce-back), except
/// across the two faces of `open_axis` (non-periodic), whose links become OpenLinks where the
/// face voxel at the ghost's lateral position is fluid. Throws std::invalid_argument when sizes
/// disagree or the open axis is periodic.
FluidDomain build_fluid_domain(const std::array<std::int64_t, 3>& n, const std::vector<std::uint8_t>& solid,
                               const std::array<bool, 3>& periodic, int open_axis = -1);

}  // namespace shearperm::lbm
