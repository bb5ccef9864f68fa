#pragma once
// Thornton & Randall (1988) approximation of the Mindlin-Deresiewicz (1953) tangential
// loading / unloading / reloading path, as restated by Thornton & Yin (1991, Powder Technol.
// 65:153) and Thornton (1999):
//   ΔT = k_s θ Δδ_t + (-1)^k μ ΔN (1 - θ),   k = 0 loading, 1 unloading, 2 reloading,
//   θ³ = 1 - (T + μΔN)/(μN)             loading (virgin curve),
//   θ³ = 1 - (T* - T + 2μΔN)/(2μN)      unloading from the turning point T*,
//   θ³ = 1 - (T - T** + 2μΔN)/(2μN)     reloading from the turning point T**,
// with k_s = 8 G* a Mindlin's initial stiffness (Eq. 5), T the force along the loading axis and the
// turning points moved with the normal force, T* += μΔN, T** -= μΔN (Thornton & Yin 1991).
// With ΔN = 0 the virgin branch integrates to Mindlin's T = μN[1 - (1 - δ_t/δ_s)^{3/2}].
//
// Three dimensions: the law acts along a loading axis u, fixed when a virgin loading starts (the
// direction the force grows in); the increment across u is taken with the same stiffness k_s θ.
// Reloading past T* or unloading past -T* rejoins a virgin curve and clears the memory; so does
// gross sliding (the next reversal then unloads from T* = μN). The special case of Mindlin &
// Deresiewicz for |ΔT| < μ|ΔN| (no slip growth) is not modelled, as in Thornton & Randall.
// R: double or Lanes<W> (lanes.hpp); the branches are selects, so W contacts step together.
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "dem/lanes.hpp"

namespace shearperm::dem {

enum class TangentialBranch : unsigned char { virgin, unloading, reloading };

/// The branch's type: the enum for one contact, its code as a double per lane for W contacts.
template <class R>
using BranchOf = std::conditional_t<IsLanes<R>::value, R, TangentialBranch>;

/// The branch b as a value of BranchOf<R>, and whether `held` is b.
template <class R>
SHEARPERM_LANE_INLINE BranchOf<R> branch_value(TangentialBranch b) {
  if constexpr (IsLanes<R>::value) return R(static_cast<double>(b));
  else return b;
}
SHEARPERM_LANE_INLINE bool is_branch(TangentialBranch held, TangentialBranch b) { return held == b; }
template <int W>
SHEARPERM_LANE_INLINE LaneMask<W> is_branch(Lanes<W> held, TangentialBranch b) { return held == static_cast<double>(b); }
SHEARPERM_LANE_INLINE TangentialBranch select(bool m, TangentialBranch a, TangentialBranch b) { return m ? a : b; }

template <class R>
struct ThorntonRandallStateOf {
  BranchOf<R> branch = branch_value<R>(TangentialBranch::virgin);
  Vec3Of<R> axis = Vec3Of<R>::Zero();  // loading axis u (zero until the first loading)
  R turning_load = R(0.0);             // T*, along u
  R turning_unload = R(0.0);           // T**, along u
  R previous_normal = R(0.0);          // N at the last step
};
using ThorntonRandallState = ThorntonRandallStateOf<double>;

template <class R, class M>
SHEARPERM_LANE_INLINE ThorntonRandallStateOf<R> select(M m, const ThorntonRandallStateOf<R>& a, const ThorntonRandallStateOf<R>& b) {
  return {select(m, a.branch, b.branch), select(m, a.axis, b.axis), select(m, a.turning_load, b.turning_load),
          select(m, a.turning_unload, b.turning_unload), select(m, a.previous_normal, b.previous_normal)};
}

/// θ for a branch (clamped to [0, 1]: θ = 0 is full slip). The three branches' θ³ are one formula,
/// 1 - (s t + t_0 + f μΔN)/(f μN), with (s, t_0, f) = (1, 0, 1) virgin, (-1, T*, 2) unloading and
/// (1, -T**, 2) reloading, so W contacts on different branches share one division.
template <class R>
SHEARPERM_LANE_INLINE R thornton_randall_theta(BranchOf<R> b, R t, R t_star, R t_2star, R friction, R normal, R d_normal) {
  const R mu_n = friction * normal;
  const MaskOf<R> virgin = is_branch(b, TangentialBranch::virgin), unloading = is_branch(b, TangentialBranch::unloading);
  const R sign = select(unloading, R(-1.0), R(1.0));
  const R offset = select(virgin, R(0.0), select(unloading, t_star, R(-t_2star)));
  const R factor = select(virgin, R(1.0), R(2.0));
  const R cube = 1.0 - (sign * t + offset + factor * (friction * d_normal)) / (factor * mu_n);
  const R theta = min_of(max_of(cube_root(max_of(cube, R(0.0))), R(0.0)), R(1.0));
  return select(mu_n <= 0.0, R(0.0), theta);
}

/// The elastic trial force after the displacement increment `ds` (of body i's contact point
/// relative to body j's, in the tangent plane), from `previous` (already rotated into the plane),
/// the initial stiffness k_s, μ and the current normal force. Updates the branch memory; the
/// Coulomb cap is applied by the caller (coulomb_limit), which reports sliding back through
/// thornton_randall_slid.
/// Not forced inline: the one-contact force loop runs faster calling it (as before it was a
/// template); the lane kernels flatten it into themselves anyway.
template <class R>
inline Vec3Of<R> thornton_randall_trial(const Vec3Of<R>& previous, const Vec3Of<R>& ds, R k_s, R friction, R normal,
                                        ThorntonRandallStateOf<R>& st) {
  using V = Vec3Of<R>;
  using M = MaskOf<R>;
  const auto code = [](TangentialBranch b) { return branch_value<R>(b); };
  const R d_normal = normal - st.previous_normal;
  st.previous_normal = normal;
  const V push = -ds;  // the direction the elastic force grows in
  const M no_axis = st.axis.squaredNorm() == 0.0;
  // no axis and no push: nothing to load along (the force stays, the memory too)
  const M idle = no_axis && push.squaredNorm() == 0.0;
  if (all_of(idle)) return previous;
  const M takes_axis = no_axis && !idle;  // a first loading: rare, so its square roots only when some contact needs them
  if (any_of(takes_axis)) st.axis = select(takes_axis, select(previous.squaredNorm() > 0.0, normalized(previous), normalized(push)), st.axis);
  R t = previous.dot(st.axis);
  const R along = push.dot(st.axis);
  // branch changes at reversals (an idle contact has no axis, so it is virgin and along = 0)
  const M virgin = is_branch(st.branch, TangentialBranch::virgin), unloading = is_branch(st.branch, TangentialBranch::unloading),
          reloading = is_branch(st.branch, TangentialBranch::reloading);
  const M starts_unloading = (virgin || reloading) && along < 0.0, starts_reloading = unloading && along > 0.0;
  st.branch = select(starts_unloading, code(TangentialBranch::unloading), select(starts_reloading, code(TangentialBranch::reloading), st.branch));
  st.turning_load = select(starts_unloading, t, st.turning_load);
  st.turning_unload = select(starts_reloading, t, st.turning_unload);
  // the memory curves move with N
  const R shift = friction * d_normal;
  st.turning_load = select(!is_branch(st.branch, TangentialBranch::virgin), R(st.turning_load + shift), st.turning_load);
  st.turning_unload = select(is_branch(st.branch, TangentialBranch::reloading), R(st.turning_unload - shift), st.turning_unload);
  const R theta = thornton_randall_theta<R>(st.branch, t, st.turning_load, st.turning_unload, friction, normal, d_normal);
  const R sign = select(is_branch(st.branch, TangentialBranch::unloading), R(-1.0), R(1.0));
  const V next = previous + k_s * theta * push + sign * friction * d_normal * (1.0 - theta) * st.axis;
  t = next.dot(st.axis);
  // back on a virgin curve: reloading past T*, or unloading past -T* (the axis then flips)
  const M rejoins_from_reloading = is_branch(st.branch, TangentialBranch::reloading) && t >= st.turning_load;
  st.branch = select(rejoins_from_reloading, code(TangentialBranch::virgin), st.branch);
  const M rejoins_from_unloading = is_branch(st.branch, TangentialBranch::unloading) && t <= -st.turning_load;
  st.branch = select(rejoins_from_unloading, code(TangentialBranch::virgin), st.branch);
  st.axis = select(rejoins_from_unloading, V(-st.axis), st.axis);
  return select(idle, previous, next);
}

/// After gross sliding (where `slid`) the memory is cleared: the next reversal unloads from T* = μN.
template <class R>
SHEARPERM_LANE_INLINE void thornton_randall_slid(MaskOf<R> slid, const Vec3Of<R>& force, ThorntonRandallStateOf<R>& st) {
  if (!any_of(slid)) return;
  st.branch = select(slid, branch_value<R>(TangentialBranch::virgin), st.branch);
  st.axis = select(slid && force.squaredNorm() > 0.0, normalized(force), st.axis);
}

}  // namespace shearperm::dem
