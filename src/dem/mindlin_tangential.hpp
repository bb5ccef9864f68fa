#pragma once
// Mindlin's initial tangential stiffness, the paper's Eq. 5 (Mindlin 1949; Johnson 1985, Eq. 7.32):
//   k_s = 8 G* √(R* δ) = 4√2 G* √(R_e δ),  G* = G/(2(2-ν)) for two equal materials,
// applied incrementally, df_t = -k_s ds, with no Thornton-Randall reduction as the tangential force
// approaches the Coulomb limit (`tangential = "mindlin"`, YADE's Law2_ScGeom_MindlinPhys_Mindlin).
// R: double or Lanes<W> (lanes.hpp).
#include <cmath>

#include "dem/lanes.hpp"

namespace shearperm::dem {

/// `root` = √(R_e δ), which the caller has already. Zero where δ ≤ 0.
template <class R>
SHEARPERM_LANE_INLINE R mindlin_stiffness(R overlap, R g_star, R root) {
  return select(overlap > 0.0, 4.0 * std::sqrt(2.0) * g_star * root, R(0.0));
}

/// The elastic trial force: `previous` (already in the current tangent plane) plus -k_s ds, ds the
/// tangential displacement increment of body i's contact point relative to body j's.
template <class R>
SHEARPERM_LANE_INLINE Vec3Of<R> mindlin_trial(const Vec3Of<R>& previous, const Vec3Of<R>& ds, R k_s) {
  return previous - k_s * ds;
}

}  // namespace shearperm::dem
