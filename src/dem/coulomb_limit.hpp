#pragma once
// Coulomb's limit on the tangential force, |f_t| ≤ μ f_n. (The work sliding dissipates is booked by
// the contact law, from the spring's work; see contact_law.hpp.)
#include <cmath>

#include "dem/vec.hpp"

namespace shearperm::dem {

struct Limited {
  Vec3 force;
  bool sliding = false;
};

inline Limited coulomb_limit(const Vec3& trial, double friction, double normal_force) {
  const double cap = friction * normal_force, size2 = trial.squaredNorm();
  if (size2 <= cap * cap) return {trial, false};
  const double size = std::sqrt(size2);
  return {size > 0 ? Vec3(trial * (cap / size)) : Vec3::Zero(), true};
}

}  // namespace shearperm::dem
