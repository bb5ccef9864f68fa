#pragma once
// Hertz normal contact, the paper's Eq. 4 (Johnson 1985, Sect. 4.2):
//   k_n = df_n/dδ = 2 E* √(R* δ) = √2 E* √(R_e δ),  f_n = (2/3) k_n δ = (4/3) E* √R* δ^{3/2},
// R_e = 2R1R2/(R1+R2) the paper's effective radius (Eq. 6; 2R for a sphere on a plane), R* = R_e/2,
// and E* = G/(1-ν) for two equal materials. Elastic energy U = ∫f dδ = (2/5) f_n δ.
// R: double or Lanes<W> (lanes.hpp).
#include <cmath>

#include "dem/lanes.hpp"

namespace shearperm::dem {

template <class R>
struct HertzNormalOf {
  R force = R(0.0);      // N, ≥ 0
  R stiffness = R(0.0);  // N/m, the tangent k_n
  R energy = R(0.0);     // J
};
using HertzNormal = HertzNormalOf<double>;

/// `root` = √(R_e δ), which the caller has already (the tangential stiffness needs it too). Zero
/// where δ ≤ 0.
template <class R>
SHEARPERM_LANE_INLINE HertzNormalOf<R> hertz_normal(R overlap, R effective_radius, R e_star, R root) {
  (void)effective_radius;  // in `root`
  const MaskOf<R> touching = overlap > 0.0;
  HertzNormalOf<R> h;
  h.stiffness = select(touching, std::sqrt(2.0) * e_star * root, R(0.0));
  h.force = select(touching, 2.0 / 3.0 * h.stiffness * overlap, R(0.0));
  h.energy = select(touching, 0.4 * h.force * overlap, R(0.0));
  return h;
}

inline HertzNormal hertz_normal(double overlap, double effective_radius, double e_star) {
  return hertz_normal(overlap, effective_radius, e_star, overlap > 0 ? std::sqrt(effective_radius * overlap) : 0.0);
}

}  // namespace shearperm::dem
