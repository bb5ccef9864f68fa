#pragma once
// The contact law (YADE's Law2 step) assembled from its sub-models, one per file: Hertz normal
// (hertz_normal.hpp), Mindlin or Thornton-Randall tangential (mindlin_tangential.hpp,
// thornton_randall_tangential.hpp), Coulomb's limit (coulomb_limit.hpp) and contact viscosity
// (contact_damping.hpp). Inputs come as arguments; the only state is the pair's own ContactState.
// R: double (one contact) or Lanes<W> (W contacts at once, contact_lanes.cpp); lanes.hpp.
#include <algorithm>
#include <cmath>

#include "dem/contact_damping.hpp"
#include "dem/coulomb_limit.hpp"
#include "dem/contact_geometry.hpp"
#include "dem/hertz_normal.hpp"
#include "dem/lanes.hpp"
#include "dem/material.hpp"
#include "dem/mindlin_tangential.hpp"
#include "dem/thornton_randall_tangential.hpp"
#include "dem/vec.hpp"

namespace shearperm::dem {

enum class TangentialModel { thornton_randall, mindlin };

/// History of one contact, carried from step to step while the pair stays in the neighbour list.
/// Kept small (the force loop streams one per listed pair); the Thornton-Randall memory and the
/// summary records live in separate arrays, allocated only when used.
template <class R>
struct ContactStateOf {
  Vec3Of<R> tangential_force = Vec3Of<R>::Zero();  // elastic part, on body i
  R tangential_energy = R(0.0);                    // work stored in the tangential spring (see contact_force)
  R normal_force = R(0.0);                         // total (elastic + viscous) at the last step, N, along -normal on i
  MaskOf<R> touching{}, sliding{};
};
using ContactState = ContactStateOf<double>;

template <class R, class M>
SHEARPERM_LANE_INLINE ContactStateOf<R> select(M m, const ContactStateOf<R>& a, const ContactStateOf<R>& b) {
  return {select(m, a.tangential_force, b.tangential_force), select(m, a.tangential_energy, b.tangential_energy),
          select(m, a.normal_force, b.normal_force), select(m, a.touching, b.touching), select(m, a.sliding, b.sliding)};
}

/// First contact time, time in contact and maxima of one pair (summary.json).
struct ContactHistory {
  double first_time = -1, duration = 0, max_overlap = 0, max_normal_force = 0;
};

/// A pair's mixed parameters (material.hpp's PairParameters) as numbers of type R.
template <class R>
struct PairParametersOf {
  R e_star, g_star, friction, damping;
};
SHEARPERM_LANE_INLINE PairParametersOf<double> pair_of(const PairParameters& p) { return {p.e_star, p.g_star, p.friction, p.damping}; }

template <class R>
struct ContactInputsOf {
  ContactGeometryOf<R> geometry;
  Vec3Of<R> relative_velocity;  // of body i's contact point relative to body j's (at t - dt/2)
  R effective_radius;           // R_e of Eq. 6 (2R against a plane)
  R damping_mass;               // m in C = β √(m k_n)
  PairParametersOf<R> pair;
  double dt;                    // the displacement increment is relative_velocity · dt
  TangentialModel tangential;
  DampingOptions damping;
};
using ContactInputs = ContactInputsOf<double>;

template <class R>
struct ContactForceOf {
  Vec3Of<R> on_i = Vec3Of<R>::Zero();  // total force on body i (body j gets the opposite)
  R elastic_energy = R(0.0);           // J stored now (Hertz + tangential spring)
  R friction_work = R(0.0);            // J this step
  R viscous_work = R(0.0);             // J this step (≥ 0)
  R hertz_force = R(0.0);              // N, the elastic normal force (the deforming cell's work uses it)
};
using ContactForce = ContactForceOf<double>;

template <class R, class M>
SHEARPERM_LANE_INLINE ContactForceOf<R> select(M m, const ContactForceOf<R>& a, const ContactForceOf<R>& b) {
  return {select(m, a.on_i, b.on_i), select(m, a.elastic_energy, b.elastic_energy), select(m, a.friction_work, b.friction_work),
          select(m, a.viscous_work, b.viscous_work), select(m, a.hertz_force, b.hertz_force)};
}

/// a b / (a + b): the reduced radius or mass of a pair.
template <class R>
SHEARPERM_LANE_INLINE R reduced(R a, R b) { return a * b / (a + b); }

/// A pair that stops touching forgets its contact (and its Thornton-Randall memory, when kept).
inline void release(ContactState& st, ThorntonRandallState* tr) {
  st = ContactState{};
  if (tr) *tr = ThorntonRandallState{};
}

/// One contact's share of the cell's affine virial: the elastic force on j (Hertz along the normal,
/// minus the stored tangential force, which acts on i) times the branch, component by component.
/// The dashpots are left out: they act on the grains' own (non-affine) motion.
template <class V, class R>
SHEARPERM_LANE_INLINE V affine_term(const V& branch, const V& normal, R hertz_force, const V& tangential_force) {
  const V elastic_on_j = hertz_force * normal - tangential_force;
  if constexpr (IsLanes<R>::value) return {elastic_on_j.x * branch.x, elastic_on_j.y * branch.y, elastic_on_j.z * branch.z};
  else return elastic_on_j.cwiseProduct(branch);
}

namespace detail {

/// The stored tangential force turned into the current tangent plane, its magnitude kept (the
/// contact frame has rotated with the pair; Luding 2008, Eq. 17).
template <class R>
SHEARPERM_LANE_INLINE Vec3Of<R> into_tangent_plane(const Vec3Of<R>& f, const Vec3Of<R>& n) {
  using V = Vec3Of<R>;
  const R size2 = f.squaredNorm();
  if (all_of(size2 == 0.0)) return f;  // new contacts: nothing to turn
  const V projected = f - f.dot(n) * n;
  const R p2 = projected.squaredNorm();
  const V turned = select(p2 > 0.0, V(projected * sqrt_of(size2 / p2)), V(V::Zero()));
  return select(size2 == 0.0, f, turned);
}

/// A frictionless contact: Coulomb's limit μN = 0 holds the tangential force (elastic and viscous)
/// at zero, so the contact always slides and stores no tangential energy; the same numbers as the
/// full law with μ = 0, without computing a tangential trial it would discard.
template <class R>
SHEARPERM_LANE_INLINE ContactForceOf<R> frictionless(const ContactInputsOf<R>& in, const HertzNormalOf<R>& hertz,
                                                     const Vec3Of<R>& normal_visc, ContactStateOf<R>& st) {
  st.sliding = true_mask<R>(), st.tangential_force = Vec3Of<R>::Zero(), st.tangential_energy = R(0.0);
  ContactForceOf<R> out;
  out.on_i = -hertz.force * in.geometry.normal + normal_visc;
  out.friction_work = R(0.0);
  out.viscous_work = -normal_visc.dot(in.relative_velocity) * in.dt;
  st.normal_force = hertz.force - normal_visc.dot(in.geometry.normal);
  out.elastic_energy = hertz.energy;
  out.hertz_force = hertz.force;
  return out;
}

}  // namespace detail

/// One step of the law for touching pairs (geometry.overlap > 0); updates `state` and, for the
/// Thornton-Randall law, its memory `tr` (may be null for Mindlin). Always inlined: the force loop
/// calls it once per touching pair (or per W pairs), and as a call its inputs and the returned
/// struct went through the stack (perf showed the caller stalled reading the result back, store
/// forwarding failing). For lanes, frictionless and frictional contacts may share a call: each lane
/// takes its own branch's numbers (a lane with μ = 0 leaves its memory `tr` alone, as one contact
/// does).
template <class R>
[[gnu::always_inline]] inline ContactForceOf<R> contact_force(const ContactInputsOf<R>& in, ContactStateOf<R>& st,
                                                              ThorntonRandallStateOf<R>* tr) {
  using detail::frictionless, detail::into_tangent_plane;
  using V = Vec3Of<R>;
  using M = MaskOf<R>;
  const V& n = in.geometry.normal;
  const R root = sqrt_of(in.effective_radius * in.geometry.overlap);  // √(R_e δ) = √2 a
  const HertzNormalOf<R> hertz = hertz_normal(in.geometry.overlap, in.effective_radius, in.pair.e_star, root);
  const R c = damping_coefficient(in.pair.damping, in.damping_mass, hertz.stiffness);
  const V v_normal = in.relative_velocity.dot(n) * n;
  const V v_tangential = in.relative_velocity - v_normal;
  const V ds = v_tangential * R(in.dt);

  // normal viscosity first: the Coulomb limit and the Thornton-Randall θ use the total normal force
  // (elastic + viscous, not below zero), so the friction impulse is μ times the normal impulse
  const V normal_visc = dashpot_force(c, v_normal, in.damping.normal);
  const R normal_total = max_of(R(0.0), R(hertz.force - normal_visc.dot(n)));

  const M without_friction = in.pair.friction == 0.0;
  if (all_of(without_friction)) return frictionless(in, hertz, normal_visc, st);  // the compaction's contacts
  // lanes only: some frictionless, some not. Their lanes' numbers are kept aside, and their
  // Thornton-Randall memory as it was (the trial below steps every lane's memory in place)
  const bool mixed = any_of(without_friction);
  ContactStateOf<R> st_frictionless;
  ContactForceOf<R> out_frictionless;
  ThorntonRandallStateOf<R> tr_before;
  if (mixed) {
    st_frictionless = st;
    out_frictionless = frictionless(in, hertz, normal_visc, st_frictionless);
    if (tr) tr_before = *tr;
  }

  // tangential: elastic trial by the chosen law, its dashpot, then Coulomb's limit on the two together
  // (a dashpot force alone may not exceed μN either; LIGGGHTS does the same)
  const R k_s = mindlin_stiffness(in.geometry.overlap, in.pair.g_star, root);
  const V previous = into_tangent_plane<R>(st.tangential_force, n);
  const bool use_tr = in.tangential == TangentialModel::thornton_randall && tr;
  const V trial = use_tr ? thornton_randall_trial(previous, ds, k_s, in.pair.friction, normal_total, *tr) : mindlin_trial(previous, ds, k_s);
  const V dashpot = dashpot_force(c, v_tangential, in.damping.tangential);
  const LimitedOf<R> limited = coulomb_limit<R>(trial + dashpot, in.pair.friction, normal_total);
  const M sliding = limited.sliding;
  st.sliding = sliding;
  // energy of the incremental spring: the work done on it, -∫f·ds (f²/2k would not do, k changes
  // with δ while the force stays); while sliding it holds f²/(2k_s) and the rest of the work is
  // dissipated by friction. The dashpot is off while sliding: the whole force sits at μN.
  const V f_new = select(sliding, limited.force, trial);
  const R work_on_spring = -0.5 * (previous + f_new).dot(ds);
  if (use_tr) thornton_randall_slid(sliding, limited.force, *tr);
  R stored = R(0.0);  // only sliding contacts use it: its division only when some contact slides
  if (any_of(sliding)) stored = select(k_s > 0.0, R(f_new.squaredNorm() / (2.0 * k_s)), R(0.0));
  const R friction_work = select(sliding, R(work_on_spring - (stored - st.tangential_energy)), R(0.0));
  st.tangential_energy = select(sliding, stored, R(st.tangential_energy + work_on_spring));
  const V tangential_visc = select(sliding, V(V::Zero()), dashpot);
  st.tangential_force = f_new;

  ContactForceOf<R> out;
  const V viscous = normal_visc + tangential_visc;
  out.on_i = -hertz.force * n + st.tangential_force + viscous;
  out.friction_work = friction_work;
  out.viscous_work = -viscous.dot(in.relative_velocity) * in.dt;
  st.normal_force = hertz.force - normal_visc.dot(n);  // along -n on i (may be < 0 at the very end)
  out.elastic_energy = hertz.energy + st.tangential_energy;
  out.hertz_force = hertz.force;
  if (!mixed) return out;
  if (use_tr) *tr = select(without_friction, tr_before, *tr);
  st = select(without_friction, st_frictionless, st);
  return select(without_friction, out_frictionless, out);
}

}  // namespace shearperm::dem
