#pragma once
// Measures of static equilibrium of a granular packing, on plain contact lists so that they can be
// checked on hand-made sets:
//  - the unbalanced force ratio: the mean magnitude of the resultant force on the grains over the
//    mean magnitude of the contact forces (YADE's `unbalancedForce`, Shop::unbalancedForce; zero in
//    static equilibrium, Cundall's usual stopping test below about 1e-3);
//  - rattlers and the mechanical coordination: grains with fewer than d + 1 = 4 contacts cannot be
//    in stable equilibrium under compressive normal forces; removing them, and again those left with
//    fewer than 4 by the removal, leaves the load-bearing network, whose mean coordination is the
//    mechanical coordination (Thornton 2000; O'Hern et al. 2003). A frictionless packing that carries
//    its load statically is isostatic or above: mechanical coordination >= 2d = 6.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "dem/vec.hpp"

namespace shearperm::dem {

/// Mean |resultant| over the grains over mean |contact force|. Throws std::invalid_argument for an
/// empty grain list; returns 0 for no contacts and no resultant, +inf for no contacts but a resultant.
double unbalanced_force_ratio(const std::vector<Vec3>& grain_resultants, const std::vector<Vec3>& contact_forces);
/// The same from the sums Σ|resultant| over `grains` grains and Σ|contact force| over `contacts`.
double unbalanced_force_ratio(double resultant_sum, std::size_t grains, double contact_sum, std::size_t contacts);

struct ContactNetwork {
  double coordination = 0;             // 2 contacts / grains, all grains
  double mechanical_coordination = 0;  // 2 contacts / grains among the grains left when the rattlers are removed
  std::size_t rattlers = 0;            // grains removed
  double rattler_fraction = 0;         // rattlers / grains
  std::vector<char> is_rattler;        // per grain: 1 when removed
};

/// `pairs`: the touching grain-grain contacts (indices into [0, grains)), each listed once. Grains
/// with fewer than `min_contacts` contacts are removed repeatedly. Throws std::invalid_argument for
/// an index out of range, a self contact or no grains.
ContactNetwork contact_network(std::size_t grains, const std::vector<std::pair<int, int>>& pairs, int min_contacts = 4);

}  // namespace shearperm::dem
