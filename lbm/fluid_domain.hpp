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

struct FluidDomain {
  std::array<std::int64_t, 3> n{0, 0, 0};       // image dimensions, x fastest
  std::array<bool, 3> periodic{false, false, false};
  int open_axis = -1;                           // axis whose two faces are open (pressure), or -1
  std::vector<OpenLink> open_links;             // their upstream entries stay -1 in `upstream`
  std::vector<std::int64_t> voxel_of_node;      // fluid node -> voxel index
  std::vector<std::int32_t> upstream;           // [q * nodes + node]: the node at x - c_q, or -1 (wall)
  std::size_t nodes() const { return voxel_of_node.size(); }
  std::size_t voxels() const { return static_cast<std::size_t>(n[0] * n[1] * n[2]); }
};

/// Builds the domain from `solid` (non-zero = solid, x fastest, n[0]·n[1]·n[2] values). Along a
/// non-periodic axis the outside of the image is wall (no-slip by half-way bounce-back), except
/// across the two faces of `open_axis` (non-periodic), whose links become OpenLinks where the
/// face voxel at the ghost's lateral position is fluid. Throws std::invalid_argument when sizes
/// disagree or the open axis is periodic.
FluidDomain build_fluid_domain(const std::array<std::int64_t, 3>& n, const std::vector<std::uint8_t>& solid,
                               const std::array<bool, 3>& periodic, int open_axis = -1);

}  // namespace shearperm::lbm
