#include "dem/packing.hpp"

#include "core/contact_stress.hpp"

#include <algorithm>
#include <istream>
#include <ostream>
#include <type_traits>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace shearperm::dem {

Particles sparse_random_packing(const GrainSizeDistribution& psd, const PeriodicBox& cell, double solid_fraction, int material, double density,
                                std::uint64_t seed) {
  if (!(solid_fraction > 0 && solid_fraction <= 0.3)) throw std::invalid_argument("sparse packing: solid fraction must be in (0, 0.3]");
  for (int a = 0; a < 3; ++a)
    if (!(cell.length(a) > 0)) throw std::invalid_argument("sparse packing: the cell needs positive lengths");
  std::mt19937_64 rng(seed);
  std::vector<double> d = sample_diameters(psd, solid_fraction * cell.length(0) * cell.length(1) * cell.length(2), rng);
  std::sort(d.begin(), d.end(), std::greater<>());
  std::uniform_real_distribution<double> u(0, 1);
  Particles p;
  // a coarse grid of the largest diameter keeps the overlap test local
  const double h = d.empty() ? 1 : d.front();
  std::array<int, 3> n{};
  for (int a = 0; a < 3; ++a) n[a] = std::max(1, static_cast<int>(cell.length(a) / h));
  std::vector<std::vector<int>> grid(static_cast<std::size_t>(n[0] * n[1] * n[2]));
  const auto cell_of = [&](const Vec3& x, int a) { return std::min(n[a] - 1, static_cast<int>((x[a] - cell.lo[a]) / cell.length(a) * n[a])); };
  for (double di : d) {
    const double r = 0.5 * di;
    bool placed = false;
    for (int attempt = 0; attempt < 100000 && !placed; ++attempt) {
      const Vec3 x(cell.lo[0] + u(rng) * cell.length(0), cell.lo[1] + u(rng) * cell.length(1), cell.lo[2] + u(rng) * cell.length(2));
      const int c[3] = {cell_of(x, 0), cell_of(x, 1), cell_of(x, 2)};
      bool free = true;
      for (int dz = -1; dz <= 1 && free; ++dz)
        for (int dy = -1; dy <= 1 && free; ++dy)
          for (int dx = -1; dx <= 1 && free; ++dx) {
            const int g[3] = {(c[0] + dx + n[0]) % n[0], (c[1] + dy + n[1]) % n[1], (c[2] + dz + n[2]) % n[2]};
            for (int k : grid[static_cast<std::size_t>(g[0] + n[0] * (g[1] + n[1] * g[2]))])
              if (cell.minimum_image(x - p.position[static_cast<std::size_t>(k)]).norm() < r + p.radius[static_cast<std::size_t>(k)]) {
                free = false;
                break;
              }
          }
      if (!free) continue;
      grid[static_cast<std::size_t>(c[0] + n[0] * (c[1] + n[1] * c[2]))].push_back(static_cast<int>(p.size()));
      p.add(x, r, material, density);
      placed = true;
    }
    if (!placed) throw std::runtime_error("sparse packing: no free place for a grain after 100000 tries; lower the solid fraction");
  }
  return p;
}

Eigen::Matrix3d world_stress(const World& w) { return world_stress(w, w.contacts()); }

Eigen::Matrix3d world_stress(const World& w, const std::vector<World::Contact>& contacts) {
  // read in place, not copied: the compaction evaluates it every few steps
  const PeriodicBox& b = w.box();
  return contact_stress(contacts, b.length(0) * b.length(1) * b.length(2), [](const World::Contact& c) -> const Vec3& { return c.branch; },
                        [](const World::Contact& c) -> const Vec3& { return c.force_on_j; });
}

double unbalanced_force_ratio(const World& w) { return unbalanced_force_ratio(w, w.contacts()); }

double unbalanced_force_ratio(const World& w, const std::vector<World::Contact>& contacts) {
  const Particles& p = w.particles();
  double resultant = 0, contact = 0;
  std::size_t grains = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.motion[i] == Motion::free && p.body[i] < 0) resultant += p.force[i].norm(), ++grains;
  for (const World::Contact& c : contacts) contact += c.force_on_j.norm();
  return unbalanced_force_ratio(resultant, grains, contact, contacts.size());
}

ContactNetwork contact_network(const World& w) {
  std::vector<std::pair<int, int>> pairs;
  for (const World::Contact& c : w.contacts()) pairs.emplace_back(c.i, c.j);
  return contact_network(w.particles().size(), pairs);
}

namespace {

double solid_fraction(const World& w) {
  double v = 0;
  for (double r : w.particles().radius) v += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const PeriodicBox& b = w.box();
  return v / (b.length(0) * b.length(1) * b.length(2));
}

void check(const World& w, const CompactionSettings& s) {
  for (int a = 0; a < 3; ++a)
    if (!w.box().periodic[a]) throw std::invalid_argument("compaction: the cell must be periodic along x, y and z");
  if (!(s.target_mean_stress > 0 && s.gas_rate > 0 && s.quasi_static_rate > 0 && s.gain > 0))
    throw std::invalid_argument("compaction: the target stress, the rates and the gain must be positive");
  if (!(s.quasi_static_from > 0 && s.quasi_static_from < 1)) throw std::invalid_argument("compaction: quasi_static_from must be a solid fraction in (0, 1)");
  if (!(s.max_unbalanced > 0 && s.max_kinetic_to_elastic > 0 && s.stress_tolerance > 0))
    throw std::invalid_argument("compaction: the equilibrium tolerances must be positive");
}

}  // namespace

Vec3 andersen_piston_mass(const World& w) {
  double grains_mass = 0;
  for (double m : w.particles().mass) grains_mass += m;
  Vec3 mass;
  for (int a = 0; a < 3; ++a) mass[a] = grains_mass * std::pow(w.box().length(a) / (2 * std::numbers::pi), 2);
  return mass;
}

Vec3 cell_force(const World& w, double target_stress) {
  const PeriodicBox& b = w.box();
  return w.elastic_virial() - Vec3::Constant(target_stress * b.length(0) * b.length(1) * b.length(2));
}

void fire_step(World& w, FireState& state, CellDof* cell) {
  Particles& p = w.particles();
  const auto free = [&p](std::size_t i) { return p.motion[i] == Motion::free && p.body[i] < 0; };
  const auto kinetic = [&w](std::size_t i) { return w.kinetic_energy(i); };  // as World::energy() sums it
  // over the threads, each sum in a fixed order (ordered_sum): the same bits for a thread count
  const bool parallel = p.size() >= 2048;
  // one pass for the four: power F·v, v·v, F·F and the kinetic energy before FIRE acts
  const Eigen::Vector4d sums = ordered_sum<Eigen::Vector4d>(p.size(), parallel, [&](std::size_t i) {
    const double k = kinetic(i);
    return free(i) ? Eigen::Vector4d(p.force[i].dot(p.velocity[i]), p.velocity[i].squaredNorm(), p.force[i].squaredNorm(), k)
                   : Eigen::Vector4d(0, 0, 0, k);
  });
  const double power = sums[0] + (cell ? cell->force.dot(cell->rate) : 0.0), vv = sums[1], ff = sums[2], kinetic_before = sums[3];
  // the kinetic energy after FIRE is summed in the pass that sets the velocities, at the step the
  // World will have next (the synchronized velocities depend on it), as World::energy() would
  double kinetic_after = 0;
  if (power > 0 && ff > 0) {
    const double alpha = state.alpha, mix = alpha * std::sqrt(vv / ff);
    if (++state.downhill_steps > 5) {
      w.set_dt(std::min(1.1 * w.dt(), state.max_dt_factor * state.nominal_dt));
      state.alpha *= 0.99;
    }
    kinetic_after = ordered_sum(p.size(), parallel, [&](std::size_t i) {
      if (free(i)) p.velocity[i] = (1 - alpha) * p.velocity[i] + mix * p.force[i];
      return kinetic(i);
    });
    // the cell's rates turn towards its acceleration f_a / M_a (the axes' masses differ by L_a²)
    const Vec3 cell_acceleration = cell ? Vec3(cell->force.cwiseQuotient(cell->mass)) : Vec3::Zero();
    if (cell && cell_acceleration.squaredNorm() > 0)
      cell->rate = (1 - alpha) * cell->rate + alpha * cell->rate.norm() / cell_acceleration.norm() * cell_acceleration;
  } else {
    if (cell) cell->rate = Vec3::Zero();
    w.set_dt(std::max(0.5 * w.dt(), state.nominal_dt));
    state.alpha = 0.1, state.downhill_steps = 0;
    kinetic_after = ordered_sum(p.size(), parallel, [&](std::size_t i) {
      if (free(i)) p.velocity[i] = Vec3::Zero(), p.angular_velocity[i] = Vec3::Zero();
      return kinetic(i);
    });
  }
  w.add_numerical_dissipation(kinetic_before - kinetic_after);
}

namespace {

struct StressError {
  Eigen::Matrix3d sigma;
  Vec3 relative = Vec3::Zero();  // (σ_aa - σ*)/σ*, < 0 below the target
  double largest = 0;            // max_a |relative_a|
};

StressError stress_error(const World& w, const std::vector<World::Contact>& contacts, double target) {
  StressError e;
  e.sigma = world_stress(w, contacts);
  for (int a = 0; a < 3; ++a) e.relative[a] = (e.sigma(a, a) - target) / target, e.largest = std::max(e.largest, std::abs(e.relative[a]));
  return e;
}

/// Each axis' strain rate: proportional to its stress error beyond `aim` (relative to σ*; zero but
/// in a restrain), capped at the quasi-static rate.
Vec3 servo_rate(const StressError& e, const Vec3& aim, double gain, const CompactionSettings& s) {
  Vec3 rate;
  for (int a = 0; a < 3; ++a) rate[a] = std::clamp(gain * (e.relative[a] - aim[a]), -s.quasi_static_rate, s.quasi_static_rate);
  return rate;
}

/// The largest |error - aim| over the axes.
double off_aim(const StressError& e, const Vec3& aim) { return (e.relative - aim).cwiseAbs().maxCoeff(); }

}  // namespace

CompactionResult compact_isotropic(World& w, const CompactionSettings& s) {
  IsotropicCompaction c(w, s);
  while (!c.finished()) c.advance();
  return c.finish();
}

// relax, enthalpy: the cell's strains descend with the grains (CellDof, fire_step), kicked by
// f = virial - σ* V each step, and stop with them; no servo. Measured on the default scene, the
// packing creeps (φ 0.652 -> 0.654) at the same pace in steps as below, but no cycles are added.
// relax, restrain: the servo is off while FIRE finds the static equilibrium of the grains in the fixed cell
// (a fixed energy landscape; a moving cell keeps setting off rearrangements, and near jamming they
// never die out). A minimum whose stresses have drifted out of the tolerance is strained back by
// the servo, and relaxed again; a drift beyond drift_limit (10%) brings the servo back at once
// (on the default scene, a relaxation let run on fell from 413 to 103 kPa over 130,000 steps).
// Relaxing lowers the stresses (the grains settle into the pores the servo's compression left), so each restrain
// aims past the target by the change the last relaxation showed on that axis (at most 5%): aiming at
// the target itself let the next minimum drift out again, 4 to 25 times over on one 2,197-grain
// cell depending on the step.
IsotropicCompaction::IsotropicCompaction(World& w, const CompactionSettings& s)
    : w_(w), s_(s), every_(std::max(1L, s.measure_every)), nominal_dt_(w.dt()) {
  check(w, s);
  // FIRE's step may grow to fire_max_step of the critical (Rayleigh) step, whatever the World's own
  // step: a cap of a multiple of the World's step put a larger step past stability, where FIRE stalls
  fresh_ = FireState{nominal_dt_, std::max(1.0, s.fire_max_step * w.critical_step() / nominal_dt_)};
  fire_ = fresh_;
  enthalpy_ = s.relax == CompactionSettings::Relax::enthalpy;
}

void IsotropicCompaction::advance() {
  if (out_.steps % every_ == 0) {
    evaluate();
    if (done_) return;
  }
  step();
  ++out_.steps;
}

void IsotropicCompaction::evaluate() {
  const CompactionSettings& s = s_;
  World& w = w_;
  w.contacts(contacts_);  // once per evaluation: the stress and the unbalanced force
  const StressError e = stress_error(w, contacts_, s.target_mean_stress);
  CompactionSettings::Progress pr{out_.steps, "gas", solid_fraction(w), e.sigma.trace() / 3, 0, 0};
  if (phase_ == Phase::gas && (pr.solid_fraction >= s.quasi_static_from || pr.mean_stress >= 0.5 * s.target_mean_stress)) phase_ = Phase::approach;
  if (phase_ == Phase::approach && e.largest < s.stress_tolerance) {
    phase_ = Phase::relax, servo_ = false, relax_start_ = e.relative;
    if (enthalpy_) cell_ = CellDof{Vec3::Zero(), cell_force(w, s.target_mean_stress), andersen_piston_mass(w)};
  }
  const auto measure_stillness = [&] {
    const Energy en = w.energy();
    pr.unbalanced = unbalanced_force_ratio(w, contacts_);
    pr.kinetic_to_elastic = en.elastic > 0 ? en.kinetic / en.elastic : 1e300;
    return pr.unbalanced < s.max_unbalanced && pr.kinetic_to_elastic < s.max_kinetic_to_elastic;
  };
  if (phase_ == Phase::relax && enthalpy_) {
    // the enthalpy's minimum: still, and every normal stress at σ*; then held in a fixed cell
    const bool at_minimum = measure_stillness() && e.largest < s.stress_tolerance;
    held_ = at_minimum ? held_ + (held_ == 0 ? 1 : every_) : 0;
    if (held_ > 0) w.set_dt(nominal_dt_), cell_.rate = Vec3::Zero();
    done_ = held_ > s.hold_steps;
  } else if (phase_ == Phase::relax) {
    if (servo_ && off_aim(e, aim_) < 0.5 * s.stress_tolerance) servo_ = false, fire_ = fresh_, relax_start_ = e.relative;
    if (!servo_ && e.largest > s.drift_limit) servo_ = true, aim_ = Vec3::Zero();
    if (!servo_) {
      const bool still = measure_stillness();
      // a relaxation whose stresses are out of the tolerance when it is nearly still (within
      // early_restrain of the unbalanced-force limit, its square of the kinetic one) will not end
      // at the target: restrain it then rather than relaxing it fully first
      const double f = s.early_restrain;
      const bool nearly_still = pr.unbalanced < f * s.max_unbalanced && pr.kinetic_to_elastic < f * f * s.max_kinetic_to_elastic;
      if ((still || nearly_still) && e.largest >= s.stress_tolerance) {  // a minimum, or nearly, but not at the target
        servo_ = true, ++out_.restrains;
        for (int a = 0; a < 3; ++a) aim_[a] = std::clamp(s.aim_fraction * (relax_start_[a] - e.relative[a]), -0.05, 0.05);
      }
      // the tests must keep holding for hold_steps of plain dynamics (no FIRE): a state FIRE has
      // just quenched is not yet known to be static
      held_ = still && !servo_ ? held_ + (held_ == 0 ? 1 : every_) : 0;
      if (held_ > 0) w.set_dt(nominal_dt_);  // the hold is plain dynamics at the World's own step
      done_ = held_ > s.hold_steps;
    } else {
      held_ = 0;
    }
  } else {
    held_ = 0;
    w.set_dt(nominal_dt_);
  }
  // while FIRE relaxes, a gentle servo (relax_gain) may follow the creep of the stresses
  const bool creep_servo = phase_ == Phase::relax && !servo_ && held_ == 0 && s.relax_gain > 0;
  const Vec3 rate = phase_ == Phase::relax && enthalpy_   ? cell_.rate
                    : phase_ == Phase::gas                ? Vec3::Constant(-s.gas_rate)
                    : phase_ == Phase::approach || servo_ ? servo_rate(e, phase_ == Phase::relax ? aim_ : Vec3::Zero(), s.gain, s)
                    : creep_servo                         ? servo_rate(e, Vec3::Zero(), s.relax_gain, s)
                                                          : Vec3::Zero();
  pr.phase = phase_ == Phase::gas ? "gas" : phase_ == Phase::approach ? "approach" : servo_ ? "relax (servo)" : "relax";
  w.set_box_strain_rate(done_ ? Vec3::Zero() : rate);
  if (s.progress) s.progress(pr);
}

void IsotropicCompaction::step() {
  World& w = w_;
  (phase_ == Phase::gas ? out_.gas_steps : phase_ == Phase::approach ? out_.approach_steps : out_.relax_steps) += 1;
  const bool descending = phase_ == Phase::relax && held_ == 0;
  const bool cell_moves = descending && enthalpy_;
  if (cell_moves) {  // the cell's leap-frog kick, with the forces at t_n (cell.force: of the state now)
    cell_.rate += w.dt() * cell_.force.cwiseQuotient(cell_.mass);
    w.set_box_strain_rate(cell_.rate);
  }
  w.step();
  // once per step, after the forces: FIRE reads it, and the next kick (FIRE changes only velocities)
  if (phase_ == Phase::relax && enthalpy_) cell_.force = cell_force(w, s_.target_mean_stress);
  if (descending) fire_step(w, fire_, cell_moves ? &cell_ : nullptr);
}

CompactionResult IsotropicCompaction::finish() {
  World& w = w_;
  CompactionResult out = out_;
  w.set_box_strain_rate(Vec3::Zero());
  w.set_dt(nominal_dt_);
  out.reached = done_;
  out.stress = world_stress(w);
  out.mean_stress = out.stress.trace() / 3;
  for (int a = 0; a < 3; ++a) out.largest_stress_deviation = std::max(out.largest_stress_deviation, std::abs(out.stress(a, a) / s_.target_mean_stress - 1));
  out.solid_fraction = solid_fraction(w);
  out.unbalanced = unbalanced_force_ratio(w);
  const Energy e = w.energy();
  out.kinetic_to_elastic = e.elastic > 0 ? e.kinetic / e.elastic : 0.0;
  out.network = contact_network(w);
  return out;
}

namespace {

template <class T>
void put(std::ostream& os, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  os.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
void get(std::istream& is, T& v) {
  if (!is.read(reinterpret_cast<char*>(&v), sizeof v)) throw std::runtime_error("compaction checkpoint truncated");
}
void put_vec(std::ostream& os, const Vec3& v) { put(os, v[0]), put(os, v[1]), put(os, v[2]); }
void get_vec(std::istream& is, Vec3& v) { get(is, v[0]), get(is, v[1]), get(is, v[2]); }

}  // namespace

// the layout: docs/formats.md (compaction checkpoint); bools as one byte each, checked on reading
void IsotropicCompaction::save(std::ostream& os) const {
  put(os, out_.steps), put(os, out_.gas_steps), put(os, out_.approach_steps), put(os, out_.relax_steps), put(os, out_.restrains);
  put(os, static_cast<std::uint8_t>(phase_)), put(os, static_cast<std::uint8_t>(servo_)), put(os, static_cast<std::uint8_t>(done_));
  put_vec(os, aim_), put_vec(os, relax_start_);
  put(os, held_), put(os, nominal_dt_);
  for (const FireState* f : {&fresh_, &fire_}) put(os, f->nominal_dt), put(os, f->max_dt_factor), put(os, f->alpha), put(os, f->downhill_steps);
  put_vec(os, cell_.rate), put_vec(os, cell_.force), put_vec(os, cell_.mass);
  if (!os) throw std::runtime_error("cannot write the compaction checkpoint");
}

void IsotropicCompaction::load(std::istream& is) {
  get(is, out_.steps), get(is, out_.gas_steps), get(is, out_.approach_steps), get(is, out_.relax_steps), get(is, out_.restrains);
  std::uint8_t phase = 0, servo = 0, done = 0;
  get(is, phase), get(is, servo), get(is, done);
  if (phase > 2 || servo > 1 || done > 1) throw std::runtime_error("compaction checkpoint corrupt (a phase or flag out of range)");
  phase_ = static_cast<Phase>(phase), servo_ = servo == 1, done_ = done == 1;
  get_vec(is, aim_), get_vec(is, relax_start_);
  get(is, held_), get(is, nominal_dt_);
  for (FireState* f : {&fresh_, &fire_}) get(is, f->nominal_dt), get(is, f->max_dt_factor), get(is, f->alpha), get(is, f->downhill_steps);
  get_vec(is, cell_.rate), get_vec(is, cell_.force), get_vec(is, cell_.mass);
  if (out_.steps < 0 || held_ < 0) throw std::runtime_error("compaction checkpoint corrupt (a negative counter)");
}

}  // namespace shearperm::dem
