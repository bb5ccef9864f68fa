#pragma once
// Coulomb's limit on the tangential force, |f_t| ≤ μ f_n. (The work sliding dissipates is booked by
// the contact law, from the spring's work; see contact_law.hpp.) R: double or Lanes<W> (lanes.hpp).
#include <cmath>

#include "dem/lanes.hpp"

namespace shearperm::dem {

template <class R>
struct LimitedOf {
  Vec3Of<R> force;
  MaskOf<R> sliding;
};
using Limited = LimitedOf<double>;

template <class R>
SHEARPERM_LANE_INLINE LimitedOf<R> coulomb_limit(const Vec3Of<R>& trial, R friction, R normal_force) {
  const R cap = friction * normal_force, size2 = trial.squaredNorm();
  const MaskOf<R> sliding = !(size2 <= cap * cap);
  if (!any_of(sliding)) return {trial, sliding};
  const R size = sqrt_of(size2);
  const Vec3Of<R> capped = select(size > 0.0, Vec3Of<R>(trial * (cap / size)), Vec3Of<R>(Vec3Of<R>::Zero()));
  return {select(sliding, capped, trial), sliding};
}

}  // namespace shearperm::dem
