// scene.json: every setting the run uses, resolved (defaults, --set, derived rates, the time step).
#include <omp.h>

#include "shear/phases.hpp"

namespace shearperm::shear {
namespace {

const char* name_of(dem::TangentialModel m) { return m == dem::TangentialModel::mindlin ? "mindlin" : "thornton-randall"; }

/// The log-normal's keys as before (d50, d10, sigma_ln), or the sieve curve's points.
nlohmann::json packing_record(const dem::ShearScene& sc) {
  nlohmann::json p{{"size", {sc.size[0], sc.size[1], sc.size[2]}}, {"sparse_solid_fraction", sc.sparse_solid_fraction}, {"seed", sc.seed}};
  if (sc.psd.is_curve()) {
    nlohmann::json curve = nlohmann::json::array();
    for (const GradationCurve::Point& q : sc.psd.curve().points()) curve.push_back({q.d, q.passing});
    p["gradation"] = curve;
  } else {
    const LogNormalPsd& l = sc.psd.log_normal();
    p["d50"] = l.d50, p["d10"] = l.quantile_by_volume(0.1), p["sigma_ln"] = l.sigma_ln;
  }
  return p;
}

}  // namespace

nlohmann::json to_json(const GradationSummary& s) {
  return {{"d10", s.d10}, {"d30", s.d30}, {"d50", s.d50}, {"d60", s.d60}, {"cu", s.cu}, {"cc", s.cc}, {"d_min", s.d_min}, {"d_max", s.d_max},
          {"mean_grain_volume", s.mean_grain_volume}, {"sauter_diameter", s.sauter_diameter}};
}

nlohmann::json resolved_scene(const dem::ShearScene& sc, const std::vector<std::string>& overrides, double dt) {
  const dem::Material& m = sc.material;
  const dem::CompactionSettings& c = sc.compaction;
  const dem::ShearSettings& sh = sc.shear;
  const dem::Settings& st = sc.settings;
  const char* components = st.damping.normal && st.damping.tangential ? "normal+tangential" : st.damping.normal ? "normal" : st.damping.tangential ? "tangential" : "none";
  return {{"scene", sc.source},
          {"overrides", overrides},
          {"threads", omp_get_max_threads()},
          {"material", {{"name", m.name}, {"shear_modulus", m.shear_modulus}, {"young", 2 * m.shear_modulus * (1 + m.poisson)}, {"poisson", m.poisson},
                        {"density", m.density}, {"friction", m.friction}, {"damping", m.damping}}},
          {"packing", packing_record(sc)},
          {"compaction", {{"mean_stress", c.target_mean_stress}, {"gas_rate", c.gas_rate}, {"quasi_static_from", c.quasi_static_from},
                          {"inertial_number", sc.compaction_inertial_number}, {"quasi_static_rate", c.quasi_static_rate}, {"gain", c.gain},
                          {"max_unbalanced", c.max_unbalanced}, {"max_kinetic_to_elastic", c.max_kinetic_to_elastic},
                          {"stress_tolerance", c.stress_tolerance}, {"measure_every", c.measure_every}, {"max_steps", c.max_steps},
                          {"hold_steps", c.hold_steps}, {"fire_max_step", c.fire_max_step},
                          {"relax", dem::CompactionSettings::name(c.relax)},
                          {"relax_gain", c.relax_gain}, {"early_restrain", c.early_restrain},
                          {"drift_limit", c.drift_limit}, {"aim_fraction", c.aim_fraction}}},
          {"shear", {{"vertical_stress", sh.vertical_stress}, {"inertial_number", sc.inertial_number}, {"shear_rate", sh.shear_rate},
                     {"strain", sc.final_strain}, {"platen_thickness", sh.platen_thickness}, {"snapshot_every", sc.snapshot_every},
                     {"ramp_strain", sh.ramp_strain},
                     {"servo", dem::name_of(sh.servo)}, {"servo_impedance_factor", sh.impedance_factor},
                     {"servo_integral_round_trips", sh.integral_round_trips}, {"servo_gain", sh.servo_gain}, {"integral_fraction", sh.integral_fraction},
                     {"stiffness_every", sh.stiffness_every}, {"settle_tolerance", sc.settle_tolerance}, {"settle_hold", sc.settle_hold}}},
          {"run", {{"dt", dt}, {"safety", st.safety}, {"tangential", name_of(st.tangential)}, {"damping_components", components},
                   {"damping_mass", st.damping_mass == dem::DampingMass::reduced ? "reduced" : "lighter"}, {"mass_damping", st.mass_damping},
                   {"skin", st.skin}}}};
}

}  // namespace shearperm::shear
