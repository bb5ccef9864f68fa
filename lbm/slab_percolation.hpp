#pragma once
// The percolating pore space and the halo layers of an image split into slabs (slab_domain.hpp),
// each rank holding only its own layers: pores labelled per slab, the labels that meet across slab
// faces or touch the inlet and outlet joined at rank 0 (a union-find over those few labels only),
// the verdict broadcast. The same voxels are kept as by keep_percolating_pores on the whole image.
#include <array>
#include <cstdint>
#include <vector>

#include "lbm/communicator.hpp"
#include "lbm/percolation.hpp"
#include "lbm/slab_domain.hpp"

namespace shearperm::lbm {

/// keep_percolating_pores along `slab.axis` for the owned layers `mask` (non-zero = solid, x
/// fastest); collective. Counts in the result are the whole image's. Throws std::invalid_argument
/// for a size mismatch.
PercolatingPores keep_percolating_pores(const Slab& slab, const std::vector<std::uint8_t>& mask, const std::array<bool, 3>& periodic,
                                        Communicator& comm);

/// The owned layers `mask` with the neighbours' layers next to them added before and after, as
/// build_slab_domain takes them (on one rank, `mask` itself, not copied); collective.
std::vector<std::uint8_t> with_halo_layers(const Slab& slab, std::vector<std::uint8_t> mask, Communicator& comm);

}  // namespace shearperm::lbm
