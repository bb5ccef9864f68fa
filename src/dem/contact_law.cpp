#include "dem/contact_law.hpp"

#include <algorithm>

#include "dem/coulomb_limit.hpp"
#include "dem/hertz_normal.hpp"
#include "dem/mindlin_tangential.hpp"

namespace shearperm::dem {
namespace {

/// The stored tangential force turned into the current tangent plane, its magnitude kept (the
/// contact frame has rotated with the pair; Luding 2008, Eq. 17).
Vec3 into_tangent_plane(const Vec3& f, const Vec3& n) {
  const double size2 = f.squaredNorm();
  if (size2 == 0) return f;
  const Vec3 projected = f - f.dot(n) * n;
  const double p2 = projected.squaredNorm();
  return p2 > 0 ? Vec3(projected * std::sqrt(size2 / p2)) : Vec3::Zero();
}

/// A frictionless contact: Coulomb's limit μN = 0 holds the tangential force (elastic and viscous)
/// at zero, so the contact always slides and stores no tangential energy; the same numbers as the
/// full law with μ = 0, without computing a tangential trial it would discard.
ContactForce frictionless(const ContactInputs& in, const HertzNormal& hertz, const Damping& normal_visc, ContactState& st) {
  st.sliding = true, st.tangential_force = Vec3::Zero(), st.tangential_energy = 0;
  ContactForce out;
  out.on_i = -hertz.force * in.geometry.normal + normal_visc.normal_force;
  out.friction_work = 0;
  out.viscous_work = -normal_visc.normal_force.dot(in.relative_velocity) * in.dt;
  st.normal_force = hertz.force - normal_visc.normal_force.dot(in.geometry.normal);
  out.elastic_energy = hertz.energy;
  return out;
}

}  // namespace

ContactForce contact_force(const ContactInputs& in, ContactState& st, ThorntonRandallState* tr) {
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
  return out;
}

}  // namespace shearperm::dem
