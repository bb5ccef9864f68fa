#include "dem/shear_scene.hpp"

#include <cmath>
#include <sstream>

#include "dem/scene_toml.hpp"

namespace shearperm::dem {
namespace {

using scene_toml::Reader;

double positive(const Reader& rd, const toml::table& t, const std::string& key, double fallback) {
  const auto v = rd.number(t, key);
  if (v && !(*v > 0)) rd.fail(*t.get(key), "'" + key + "' must be positive");
  return v.value_or(fallback);
}

const toml::table& section(const Reader& rd, const toml::table& root, const std::string& name, const toml::table& empty) {
  const toml::node* n = root.get(name);
  if (!n) return empty;
  if (!n->as_table()) rd.fail(*n, "'" + name + "' must be a [" + name + "] table");
  return *n->as_table();
}

/// [packing] gradation = [[d, percent passing by volume], ...], from 0% at the smallest grain to 100%.
GradationCurve read_gradation(const Reader& rd, const toml::table& t) {
  const toml::node& n = *t.get("gradation");
  const toml::array* rows = n.as_array();
  const std::string hint = "give [[d_m, percent_passing], ...] with d increasing, from 0 to 100 percent, e.g. [[0.5e-3, 0], [1e-3, 50], [1.6e-3, 100]]";
  if (!rows) rd.fail(n, "'gradation' must be an array of [d, percent passing] pairs", hint);
  std::vector<GradationCurve::Point> points;
  for (const toml::node& row : *rows) {
    const toml::array* pair = row.as_array();
    const auto d = pair && pair->size() == 2 ? (*pair)[0].value<double>() : std::nullopt;
    const auto passing = pair && pair->size() == 2 ? (*pair)[1].value<double>() : std::nullopt;
    if (!d || !passing || !std::isfinite(*d) || !std::isfinite(*passing)) rd.fail(row, "each gradation point must be [d in m, percent passing]", hint);
    points.push_back({*d, *passing});
  }
  try {
    return GradationCurve(points);
  } catch (const std::invalid_argument& e) {
    rd.fail(n, std::string("impossible gradation curve: ") + e.what(), hint);
  }
}

void read_packing(const Reader& rd, const toml::table& t, ShearScene& s) {
  rd.only_keys(t, "packing", {"d50", "d10", "gradation", "size", "sparse_solid_fraction", "expected_solid_fraction", "seed"});
  if (t.get("gradation")) {
    if (t.get("d50") || t.get("d10")) rd.fail(*t.get("gradation"), "[packing] takes either 'gradation' or 'd50' and 'd10', not both");
    s.psd = read_gradation(rd, t);
  } else {
    const double d50 = rd.required(t, "d50", "packing"), d10 = rd.required(t, "d10", "packing");
    if (!(d10 > 0 && d10 < d50)) rd.fail(*t.get("d10"), "impossible grain sizes: need 0 < d10 < d50", "the paper's sand: d50 = 1.0e-3, d10 = 0.754e-3");
    s.psd = LogNormalPsd::from_d10(d50, d10);
  }
  const auto size = rd.vector(t, "size");
  if (!size) rd.fail(t, "[packing] needs 'size' = [x, y, z] of the compacted assembly (m)");
  if (!(size->minCoeff() > 0)) rd.fail(*t.get("size"), "size must be positive along x, y and z");
  s.size = *size;
  s.sparse_solid_fraction = positive(rd, t, "sparse_solid_fraction", 0.25);
  if (s.sparse_solid_fraction > 0.3) rd.fail(*t.get("sparse_solid_fraction"), "sparse_solid_fraction must be <= 0.3 (random placement jams above)");
  s.expected_solid_fraction = positive(rd, t, "expected_solid_fraction", 0.65);
  if (s.expected_solid_fraction >= 0.75) rd.fail(*t.get("expected_solid_fraction"), "expected_solid_fraction must be below 0.75");
  const auto seed = rd.number(t, "seed").value_or(1.0);
  if (seed < 0 || seed != std::floor(seed)) rd.fail(*t.get("seed"), "seed must be a whole number >= 0");
  s.seed = static_cast<std::uint64_t>(seed);
}

void read_compaction(const Reader& rd, const toml::table& t, ShearScene& s) {
  rd.only_keys(t, "compaction", {"mean_stress", "gas_rate", "quasi_static_from", "inertial_number", "gain", "max_unbalanced", "max_kinetic_to_elastic",
                                 "stress_tolerance", "max_steps", "hold_steps", "fire_max_step", "relax", "relax_gain", "early_restrain",
                                 "drift_limit", "aim_fraction"});
  CompactionSettings& c = s.compaction;
  c.target_mean_stress = positive(rd, t, "mean_stress", c.target_mean_stress);
  c.gas_rate = positive(rd, t, "gas_rate", c.gas_rate);
  c.quasi_static_from = positive(rd, t, "quasi_static_from", c.quasi_static_from);
  if (c.quasi_static_from >= 0.7) rd.fail(*t.get("quasi_static_from"), "quasi_static_from must be a solid fraction below jamming (< 0.7)");
  s.compaction_inertial_number = positive(rd, t, "inertial_number", s.compaction_inertial_number);
  c.gain = positive(rd, t, "gain", c.gain);
  c.max_unbalanced = positive(rd, t, "max_unbalanced", c.max_unbalanced);
  c.max_kinetic_to_elastic = positive(rd, t, "max_kinetic_to_elastic", c.max_kinetic_to_elastic);
  c.stress_tolerance = positive(rd, t, "stress_tolerance", c.stress_tolerance);
  c.max_steps = static_cast<long>(positive(rd, t, "max_steps", static_cast<double>(c.max_steps)));
  c.hold_steps = static_cast<long>(positive(rd, t, "hold_steps", static_cast<double>(c.hold_steps)));
  c.fire_max_step = positive(rd, t, "fire_max_step", c.fire_max_step);
  if (const auto relax = rd.text(t, "relax")) {
    if (*relax == "enthalpy") c.relax = CompactionSettings::Relax::enthalpy;
    else if (*relax == "restrain") c.relax = CompactionSettings::Relax::restrain;
    else rd.fail(*t.get("relax"), "relax must be \"enthalpy\" or \"restrain\"");
  }
  c.early_restrain = positive(rd, t, "early_restrain", c.early_restrain);
  if (c.early_restrain < 1) rd.fail(*t.get("early_restrain"), "early_restrain must be >= 1 (1: restrain only at a minimum)");
  c.drift_limit = positive(rd, t, "drift_limit", c.drift_limit);
  c.aim_fraction = rd.number(t, "aim_fraction").value_or(c.aim_fraction);
  if (!(c.aim_fraction >= 0 && c.aim_fraction <= 1)) rd.fail(*t.get("aim_fraction"), "aim_fraction must be in [0, 1] (0: aim at the target itself)");
  c.relax_gain = rd.number(t, "relax_gain").value_or(c.relax_gain);
  if (!(c.relax_gain >= 0)) rd.fail(*t.get("relax_gain"), "relax_gain must be >= 0 (0: the cell is fixed while the grains relax)");
  // I = γ̇ d √(ρ/p) at the target stress (GDR MiDi 2004)
  c.quasi_static_rate = s.compaction_inertial_number / (s.psd.d50() * std::sqrt(s.material.density / c.target_mean_stress));
}

void read_shear(const Reader& rd, const toml::table& t, ShearScene& s) {
  rd.only_keys(t, "shear", {"vertical_stress", "inertial_number", "strain", "platen_thickness", "snapshot_every", "ramp_strain", "servo",
                            "servo_impedance_factor", "servo_integral_round_trips", "servo_gain", "settle_hold", "settle_tolerance"});
  ShearSettings& sh = s.shear;
  sh.vertical_stress = positive(rd, t, "vertical_stress", s.compaction.target_mean_stress);
  s.inertial_number = positive(rd, t, "inertial_number", 1e-3);
  s.final_strain = positive(rd, t, "strain", 0.2);
  s.snapshot_every = positive(rd, t, "snapshot_every", 0.02);
  sh.platen_thickness = positive(rd, t, "platen_thickness", 2 * s.psd.d50());
  if (sh.platen_thickness > 0.25 * s.size[1]) rd.fail(t, "platen_thickness must be at most a quarter of the height");
  sh.ramp_strain = rd.number(t, "ramp_strain").value_or(sh.ramp_strain);
  if (sh.ramp_strain < 0) rd.fail(*t.get("ramp_strain"), "ramp_strain must be >= 0");
  if (const auto law = rd.text(t, "servo")) {
    if (*law == "impedance") sh.servo = ServoLaw::impedance;
    else if (*law == "step_fraction") sh.servo = ServoLaw::step_fraction;
    else rd.fail(*t.get("servo"), "servo must be \"impedance\" (absorbing, physical time) or \"step_fraction\" (a fraction of the error per step)");
  }
  sh.impedance_factor = positive(rd, t, "servo_impedance_factor", sh.impedance_factor);
  sh.integral_round_trips = positive(rd, t, "servo_integral_round_trips", sh.integral_round_trips);
  sh.servo_gain = positive(rd, t, "servo_gain", sh.servo_gain);
  if (sh.servo_gain >= 1) rd.fail(*t.get("servo_gain"), "servo_gain must be in (0, 1)");
  s.settle_hold = static_cast<long>(positive(rd, t, "settle_hold", static_cast<double>(s.settle_hold)));
  s.settle_tolerance = positive(rd, t, "settle_tolerance", s.settle_tolerance);
  // I = γ̇ d √(ρ/p)  =>  γ̇ = I / (d50 √(ρ/σ_yy))
  sh.shear_rate = s.inertial_number / (s.psd.d50() * std::sqrt(s.material.density / sh.vertical_stress));
}

}  // namespace

PeriodicBox ShearScene::sparse_cell() const {
  PeriodicBox b;
  b.hi = size * std::cbrt(expected_solid_fraction / sparse_solid_fraction);
  b.periodic = {true, true, true};
  return b;
}

ShearScene load_shear_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  const Reader rd{path.string()};
  const toml::table root = scene_toml::parse_with_overrides(path, overrides);
  // [campaign] belongs to `shearperm reproduce` (pipeline/campaign_settings), which checks it
  rd.only_keys(root, "top level", {"material", "packing", "compaction", "shear", "run", "campaign"});
  ShearScene s;
  s.source = path.string();
  s.settings.safety = 0.3;
  s.settings.record_contacts = false;  // thousands of grains: per-pair records are not wanted
  const toml::table empty;
  const toml::node* m = root.get("material");
  if (!m || !m->as_table()) throw InputError(path.string(), m ? static_cast<long>(m->source().begin.line) : 0, "the scene needs one [material] table",
                                             "name, shear_modulus or young, poisson, density, friction, damping");
  s.material = scene_toml::read_material(rd, *m->as_table());
  const toml::node* pk = root.get("packing");
  if (!pk || !pk->as_table()) throw InputError(path.string(), 0, "the scene needs a [packing] table", "d50, d10, size = [x, y, z]");
  read_packing(rd, *pk->as_table(), s);
  read_compaction(rd, section(rd, root, "compaction", empty), s);
  read_shear(rd, section(rd, root, "shear", empty), s);
  const toml::table& run = section(rd, root, "run", empty);
  std::set<std::string> keys = scene_toml::kSettingsKeys;
  keys.insert({"history_every", "checkpoint_every", "compaction_checkpoint_every", "profile_every", "profile_slabs"});
  rd.only_keys(run, "run", keys);
  scene_toml::read_settings(rd, run, s.settings);
  s.history_every = static_cast<long>(rd.number(run, "history_every").value_or(0.0));
  s.checkpoint_every = static_cast<long>(rd.number(run, "checkpoint_every").value_or(0.0));
  s.compaction_checkpoint_every = static_cast<long>(rd.number(run, "compaction_checkpoint_every").value_or(0.0));
  s.profile_every = static_cast<long>(rd.number(run, "profile_every").value_or(0.0));
  s.profile_slabs = static_cast<int>(rd.number(run, "profile_slabs").value_or(0.0));
  if (s.history_every < 0 || s.checkpoint_every < 0 || s.compaction_checkpoint_every < 0 || s.profile_every < 0 || s.profile_slabs < 0)
    rd.fail(run, "history_every, checkpoint_every, compaction_checkpoint_every, profile_every and profile_slabs must be >= 0");
  return s;
}

std::string shear_scene_text(const std::filesystem::path& scene, const std::vector<std::string>& overrides) {
  toml::table root = scene_toml::parse_with_overrides(scene, overrides);
  root.erase("campaign");
  std::ostringstream out;
  out << toml::toml_formatter(root, toml::format_flags::none);
  return out.str();
}

}  // namespace shearperm::dem
