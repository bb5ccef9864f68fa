#pragma once
// The contact law (YADE's Law2 step) assembled from its sub-models, one per file: Hertz normal
// (hertz_normal.hpp), Mindlin or Thornton-Randall tangential (mindlin_tangential.hpp,
// thornton_randall_tangential.hpp), Coulomb's limit (coulomb_limit.hpp) and contact viscosity
// (contact_damping.hpp). Inputs come as arguments; the only state is the pair's own ContactState.
#include <algorithm>
#include <cmath>

#include "dem/contact_damping.hpp"
#include "dem/coulomb_limit.hpp"
#include "dem/contact_geometry.hpp"
#include "dem/hertz_normal.hpp"
#include "dem/material.hpp"
#include "dem/mindlin_tangential.hpp"
#include "dem/thornton_randall_tangential.hpp"
#include "dem/vec.hpp"

namespace shearperm::dem {

enum class TangentialModel { thornton_randall, mindlin };

/// History of one contact, carried from step to step while the pair stays in the neighbour list.
/// Kept small (the force loop streams one per listed pair); the Thornton-Randall memory and the
/// summary records live in separate arrays, allocated only when used.
struct ContactState {
  Vec3 tangential_force = Vec3::Zero();  // elastic part, on body i
  double tangential_energy = 0;          // work stored in the tangential spring (see contact_force)
  double normal_force = 0;               // total (elastic + viscous) at the last step, N, along -normal on i
  bool touching = false, sliding = false;
};

/// First contact time, time in contact and maxima of one pair (summary.json).
struct ContactHistory {
  double first_time = -1, duration = 0, max_overlap = 0, max_normal_force = 0;
};

struct ContactInputs {
  ContactGeometry geometry;
  Vec3 relative_velocity;     // of body i's contact point relative to body j's (at t - dt/2)
  double effective_radius;    // R_e of Eq. 6 (2R against a plane)
  double damping_mass;        // m in C = β √(m k_n)
  PairParameters pair;
  double dt;                  // the displacement increment is relative_velocity · dt
  TangentialModel tangential;
  DampingOptions damping;
};

struct ContactForce {
  Vec3 on_i = Vec3::Zero();  // total force on body i (body j gets the opposite)
  double elastic_energy = 0;  // J stored now (Hertz + tangential spring)
  double friction_work = 0;  // J this step
  double viscous_work = 0;   // J this step (≥ 0)
  double hertz_force = 0;    // N, the elastic normal force (the deforming cell's work uses it)
};

namespace detail {

/// The stored tangential force turned into the current tangent plane, its magnitude kept (the
/// contact frame has rotated with the pair; Luding 2008, Eq. 17).
inline Vec3 into_tangent_plane(const Vec3& f, const Vec3& n) {
  const double size2 = f.squaredNorm();
  if (size2 == 0) return f;
  const Vec3 projected = f - f.dot(n) * n;
  const double p2 = projected.squaredNorm();
  return p2 > 0 ? Vec3(projected * std::sqrt(size2 / p2)) : Vec3::Zero();
}

/// A frictionless contact: Coulomb's limit μN = 0 holds the tangential force (elastic and viscous)
/// at zero, so the contact always slides and stores no tangential energy; the same numbers as the
/// full law with μ = 0, without computing a tangential trial it would discard.
inline ContactForce frictionless(const ContactInputs& in, const HertzNormal& hertz, const Damping& normal_visc, ContactState& st) {
  st.sliding = true, st.tangential_force = Vec3::Zero(), st.tangential_energy = 0;
  ContactForce out;
  out.on_i = -hertz.force * in.geometry.normal + normal_visc.normal_force;
  out.friction_work = 0;
  out.viscous_work = -normal_visc.normal_force.dot(in.relative_velocity) * in.dt;
  st.normal_force = hertz.force - normal_visc.normal_force.dot(in.geometry.normal);
  out.elastic_energy = hertz.energy;
  out.hertz_force = hertz.force;
  return out;
}

}  // namespace detail

/// One step of the law for a touching pair (geometry.overlap > 0); updates `state` and, for the
/// Thornton-Randall law, its memory `tr` (may be null for Mindlin). Always inlined: the force loop
/// calls it once per touching pair, and as a call its inputs and the returned struct went through
/// the stack (perf showed the caller stalled reading the result back, store forwarding failing).
[[gnu::always_inline]] inline ContactForce contact_force(const ContactInputs& in, ContactState& st, ThorntonRandallState* tr) {
  using detail::frictionless, detail::into_tangent_plane;
  const Vec3& n = in.geometry.normal;
  const double root = std::sqrt(in.effective_radius * in.geometry.overlap);  // √(R_e δ) = √2 a
  const HertzNormal hertz = hertz_normal(in.geometry.overlap, in.effective_radius, in.pair.e_star, root);
  const double c = damping_coefficient(in.pair.damping, in.damping_mass, hertz.stiffness);
  const Vec3 v_normal = in.relative_velocity.dot(n) * n;
  const Vec3 v_tangential = in.relative_velocity - v_normal;
  const Vec3 ds = v_tangential * in.dt;

  // normal viscosity first: the Coulomb limit and the Thornton-Randall θ use the total normal force
  // (elastic + viscous, not below zero), so the friction impulse is μ times the normal impulse
  const Damping normal_visc = contact_damping(c, v_normal, Vec3::Zero(), false, in.damping);
  const double normal_total = std::max(0.0, hertz.force - normal_visc.normal_force.dot(n));

  if (in.pair.friction == 0) return frictionless(in, hertz, normal_visc, st);  // the compaction's contacts

  // tangential: elastic trial by the chosen law, its dashpot, then Coulomb's limit on the two together
  // (a dashpot force alone may not exceed μN either; LIGGGHTS does the same)
  const double k_s = mindlin_stiffness(in.geometry.overlap, in.effective_radius, in.pair.g_star, root);
  const Vec3 previous = into_tangent_plane(st.tangential_force, n);
  const bool use_tr = in.tangential == TangentialModel::thornton_randall && tr;
  const Vec3 trial = use_tr ? thornton_randall_trial(previous, ds, k_s, in.pair.friction, normal_total, *tr) : mindlin_trial(previous, ds, k_s);
  const Damping dashpot = contact_damping(c, Vec3::Zero(), v_tangential, false, in.damping);
  const Limited limited = coulomb_limit(trial + dashpot.tangential_force, in.pair.friction, normal_total);
  st.sliding = limited.sliding;
  Vec3 tangential_visc = Vec3::Zero();
  double friction_work = 0;
  // energy of the incremental spring: the work done on it, -∫f·ds (f²/2k would not do, k changes
  // with δ while the force stays); while sliding it holds f²/(2k_s) and the rest of the work is
  // dissipated by friction
  const Vec3 f_new = st.sliding ? limited.force : trial;
  const double work_on_spring = -0.5 * (previous + f_new).dot(ds);
  if (st.sliding) {  // the dashpot is off while sliding; the whole force sits at μN
    if (use_tr) thornton_randall_slid(limited.force, *tr);
    const double stored = k_s > 0 ? f_new.squaredNorm() / (2 * k_s) : 0.0;
    friction_work = work_on_spring - (stored - st.tangential_energy);
    st.tangential_energy = stored;
  } else {
    st.tangential_energy += work_on_spring;
    tangential_visc = dashpot.tangential_force;
  }
  st.tangential_force = f_new;

  ContactForce out;
  const Vec3 viscous = normal_visc.normal_force + tangential_visc;
  out.on_i = -hertz.force * n + st.tangential_force + viscous;
  out.friction_work = friction_work;
  out.viscous_work = -viscous.dot(in.relative_velocity) * in.dt;
  st.normal_force = hertz.force - normal_visc.normal_force.dot(n);  // along -n on i (may be < 0 at the very end)
  out.elastic_energy = hertz.energy + st.tangential_energy;
  out.hertz_force = hertz.force;
  return out;
}

}  // namespace shearperm::dem
