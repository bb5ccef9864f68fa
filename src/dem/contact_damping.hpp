#pragma once
// Contact viscosity, the paper's Eq. 7: f = -C v with C = β √(m k_n) (β = 0.12 in the paper), on the
// normal and/or tangential components of the relative velocity of the contact points. The
// tangential part is switched off while the contact slides (sliding then dissipates, the paper's
// rule, also LIGGGHTS'); the normal part stays, since it sets the restitution. Which mass m and
// which components are scene options (DampingOptions, Settings::damping_mass); the defaults read
// the paper as the pair's reduced mass m* and both components. R: double or Lanes<W> (lanes.hpp).
#include <cmath>

#include "dem/lanes.hpp"

namespace shearperm::dem {

struct DampingOptions {
  bool normal = true, tangential = true;
};

/// The viscosity coefficient C = β √(m k_n) (0 unless β > 0 and k_n > 0).
template <class R>
SHEARPERM_LANE_INLINE R damping_coefficient(R beta, R mass, R k_n) {
  return select(beta > 0.0 && k_n > 0.0, beta * sqrt_of(mass * k_n), R(0.0));
}

/// The dashpot force -c v on body i for a given coefficient c (damping_coefficient), zero where
/// c ≤ 0 or the component is off in `options` (`on`: the normal or the tangential option).
template <class R>
SHEARPERM_LANE_INLINE Vec3Of<R> dashpot_force(R c, const Vec3Of<R>& v, bool on) {
  if (!on) return Vec3Of<R>::Zero();
  return select(c > 0.0, Vec3Of<R>(-c * v), Vec3Of<R>(Vec3Of<R>::Zero()));
}

}  // namespace shearperm::dem
