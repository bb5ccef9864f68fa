#pragma once
// The spatial sort of the grains, done once when a World is built: grains near in space become
// near in memory, so the force loop finds a pair's second grain in the cache (LAMMPS sorts its
// atoms into bins the same way, Atom::sort; so does LIGGGHTS). Nothing here throws.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/periodic_box.hpp"
#include "dem/particles.hpp"

namespace shearperm::dem {

/// Below this many grains the order given is kept (the sort would not pay off).
constexpr std::size_t kSpatialSortMin = 1024;

/// The sort's axes, slowest first: z, y, x, unless z is periodic and another axis is not (the
/// shear's y, between the platens); that axis then comes first. No pairs cross its faces, so equal
/// shares of the pairs cost alike on every thread (with z slowest, the first thread's pairs across
/// the periodic z face reached the far end of the arrays).
std::array<int, 3> sort_axes(const shearperm::PeriodicBox& box);

/// Sorts the particles (every array of `p`) by cell of the interaction range along sort_axes(box),
/// stably, when there are at least kSpatialSortMin of them, and renumbers the bodies' members.
/// Returns the original index of each particle in the new order (the identity below the threshold).
std::vector<std::int32_t> sort_spatially(Particles& p, std::vector<RigidBody>& bodies, const shearperm::PeriodicBox& box);

}  // namespace shearperm::dem
