#include "dem/simple_shear.hpp"

#include <algorithm>
#include <cmath>
#include <istream>
#include <ostream>
#include <stdexcept>

namespace shearperm::dem {
namespace {

constexpr int kBottom = 0, kTop = 1;  // body indices

std::vector<Platen> classify(const Particles& g, const PeriodicBox& cell, const ShearSettings& s) {
  if (!(cell.periodic[0] && cell.periodic[1] && cell.periodic[2])) throw std::invalid_argument("simple shear: the compacted cell must be periodic in x, y and z");
  if (!(s.platen_thickness > 0 && s.platen_thickness <= 0.25 * cell.length(1)))
    throw std::invalid_argument("simple shear: platen thickness must be in (0, height/4]");
  if (!(s.vertical_stress > 0)) throw std::invalid_argument("simple shear: the vertical stress must be positive");
  if (!(s.shear_rate > 0)) throw std::invalid_argument("simple shear: the shear rate must be positive");
  if (!(s.servo_gain > 0 && s.servo_gain < 1)) throw std::invalid_argument("simple shear: the servo gain must be in (0, 1)");
  if (!(s.impedance_factor > 0 && s.integral_round_trips > 0))
    throw std::invalid_argument("simple shear: the servo's impedance factor and integral round trips must be positive");
  if (!(s.ramp_strain >= 0) || s.stiffness_every < 1) throw std::invalid_argument("simple shear: ramp strain >= 0 and stiffness_every >= 1");
  std::vector<Platen> out(g.size(), Platen::none);
  std::array<std::size_t, 3> count{};
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double y = g.position[i][1];
    if (y < cell.lo[1] + s.platen_thickness) out[i] = Platen::bottom;
    else if (y >= cell.hi[1] - s.platen_thickness) out[i] = Platen::top;
    ++count[static_cast<std::size_t>(out[i])];
  }
  if (count[1] == 0 || count[2] == 0) throw std::invalid_argument("simple shear: a platen slab holds no grain; make it thicker");
  return out;
}

World build_world(const Particles& grains, std::vector<Material> materials, const PeriodicBox& cell, const Settings& settings,
                  const std::vector<Platen>& platen) {
  Particles p = grains;
  std::fill(p.velocity.begin(), p.velocity.end(), Vec3::Zero());  // start the shear from rest
  std::fill(p.angular_velocity.begin(), p.angular_velocity.end(), Vec3::Zero());
  std::vector<RigidBody> bodies(2);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (platen[i] != Platen::none) bodies[platen[i] == Platen::bottom ? kBottom : kTop].members.push_back(static_cast<int>(i));
  for (RigidBody& b : bodies) b.driven = {true, true, true}, b.velocity = Vec3::Zero();  // top: x by the driver, y by the servo
  PeriodicBox open = cell;
  open.periodic[1] = false;  // broken at the start of shear (the paper's Sect. 2.1.2)
  return World(std::move(p), std::move(materials), {}, open, settings, std::move(bodies));
}

}  // namespace

SimpleShear::SimpleShear(const Particles& grains, std::vector<Material> materials, const PeriodicBox& cell, Settings settings,
                         const ShearSettings& shear)
    : cell_(cell),
      settings_(shear),
      platen_(classify(grains, cell, shear)),
      world_(build_world(grains, std::move(materials), cell, settings, platen_)),
      initial_height_(cell.length(1) - 2 * shear.platen_thickness) {
  const auto& r = world_.particles().radius;
  step_cap_ = 0.01 * *std::min_element(r.begin(), r.end());
  free_grains_ = static_cast<std::size_t>(std::count(platen_.begin(), platen_.end(), Platen::none));
  const Particles& p = world_.particles();
  for (std::size_t k = 0; k < p.size(); ++k)
    if (platen_[world_.original_index(k)] == Platen::none) free_mass_ += p.mass[k];
  update_stiffness();
  const double per_step = stiffness_ * world_.dt() / (area() * servo_impedance());
  if (settings_.servo == ServoLaw::impedance && !(per_step < 1))
    throw std::invalid_argument(
        "simple shear: the impedance servo cannot settle at this step: its per-step correction K dt / (A Z) is " + std::to_string(per_step) +
        " (>= 1 overshoots every step); raise shear.servo_impedance_factor or lower run.safety");
}

double SimpleShear::servo_impedance() const {
  if (settings_.servo == ServoLaw::impedance) return settings_.impedance_factor * impedance();
  return stiffness_ * world_.dt() / (settings_.servo_gain * area());
}

double SimpleShear::platen_normal_stress() const { return world_.bodies()[kTop].contact_force[1] / area(); }
double SimpleShear::platen_shear_stress() const { return -world_.bodies()[kTop].contact_force[0] / area(); }

void SimpleShear::update_stiffness() {
  // K = Σ dF_n/dδ n_y² over the top platen's contacts with free grains; Hertz: dF/dδ = 3F/(2δ).
  // M = (1/V) Σ dF_n/dδ l² n_y⁴ over the free-free contacts: σ_yy of an affine strain ε_yy of the
  // normal springs (Voigt; the tangential springs left out), V = A H.
  const Particles& p = world_.particles();
  stiffness_ = 0;
  double modulus_sum = 0;
  world_.contacts(contacts_);
  for (const World::Contact& c : contacts_) {
    const Platen pi = platen_[static_cast<std::size_t>(c.i)], pj = platen_[static_cast<std::size_t>(c.j)];
    const double reach = p.radius[world_.index_of(static_cast<std::size_t>(c.i))] + p.radius[world_.index_of(static_cast<std::size_t>(c.j))];
    const double length = c.branch.norm(), overlap = reach - length, ny = c.branch[1] / length;
    if (!(overlap > 0 && c.normal_force > 0)) continue;
    const double kn = 1.5 * c.normal_force / overlap;
    if ((pi == Platen::top) != (pj == Platen::top)) stiffness_ += kn * ny * ny;
    if (pi == Platen::none && pj == Platen::none) modulus_sum += kn * length * length * ny * ny * ny * ny;
  }
  const double volume = area() * height();
  bulk_density_ = free_mass_ / volume;
  wave_speed_ = bulk_density_ > 0 ? std::sqrt(modulus_sum / volume / bulk_density_) : 0.0;
}

double SimpleShear::servo_speed(double error) {
  const double dt = world_.dt(), cap = step_cap_ / dt;
  if (settings_.servo == ServoLaw::impedance) {
    const double z = servo_impedance();
    if (!(z > 0)) return -cap;  // no contact yet: approach
    const double integral_time = settings_.integral_round_trips * 2 * height() / wave_speed_;
    integral_speed_ = std::clamp(integral_speed_ + dt * error / (z * integral_time), -cap, cap);
    return error / z + integral_speed_;
  }
  // step_fraction: the proportional part a fraction α of the error per step; the integral part the
  // steady speed a dilating sample needs (a proportional servo alone lags a constant dilation rate
  // by v dt K / (α A), 6% of σ_yy on the small test scene). Written as a displacement per step, as
  // before the impedance law, so that its runs repeat bit for bit.
  const double correction = stiffness_ > 0 ? error * area() / stiffness_ : -step_cap_;
  integral_speed_ = std::clamp(integral_speed_ + settings_.servo_gain * settings_.integral_fraction * correction / dt, -cap, cap);
  const double dy = stiffness_ > 0 ? settings_.servo_gain * correction + integral_speed_ * dt : -step_cap_;
  return std::clamp(dy, -step_cap_, step_cap_) / dt;
}

void SimpleShear::apply_servo(double speed_x) {
  if (servo_steps_++ % settings_.stiffness_every == 0) update_stiffness();
  const double error = platen_normal_stress() - settings_.vertical_stress;  // > 0: too much load, move up
  const double cap = step_cap_ / world_.dt();
  world_.bodies()[kTop].velocity = Vec3(speed_x, std::clamp(servo_speed(error), -cap, cap), 0);
}

SettleResult SimpleShear::settle(double tolerance, long hold, long max_steps) {
  long held = 0, s = 0;
  for (; s < max_steps && held < hold; ++s) {
    apply_servo(0);
    const double vy = world_.bodies()[kTop].velocity[1];
    world_.step();
    displacement_[1] += world_.dt() * vy;
    held = std::abs(platen_normal_stress() / settings_.vertical_stress - 1) < tolerance ? held + 1 : 0;
  }
  world_.bodies()[kTop].velocity = Vec3::Zero();
  // the shear starts from the settled height: strain and height are measured from here
  initial_height_ += displacement_[1];
  displacement_ = Vec3::Zero();
  return {held >= hold, platen_normal_stress() / settings_.vertical_stress - 1, static_cast<double>(s) * world_.dt(), s};
}

void SimpleShear::step() {
  const double dt = world_.dt();
  const double full = settings_.shear_rate * initial_height_;
  const double ramp_time = settings_.ramp_strain / settings_.shear_rate;
  const double t = static_cast<double>(shear_steps_) * dt;
  apply_servo(ramp_time > 0 ? full * std::min(1.0, t / ramp_time) : full);
  const Vec3 v = world_.bodies()[kTop].velocity;
  world_.step();
  displacement_ += dt * v;
  ++shear_steps_;
}

void SimpleShear::save(std::ostream& os) const {
  world_.save(os);
  os.write(reinterpret_cast<const char*>(displacement_.data()), sizeof(double) * 3);
  os.write(reinterpret_cast<const char*>(&initial_height_), sizeof initial_height_);
  os.write(reinterpret_cast<const char*>(&stiffness_), sizeof stiffness_);
  os.write(reinterpret_cast<const char*>(&integral_speed_), sizeof integral_speed_);
  os.write(reinterpret_cast<const char*>(&shear_steps_), sizeof shear_steps_);
  os.write(reinterpret_cast<const char*>(&servo_steps_), sizeof servo_steps_);
  os.write(reinterpret_cast<const char*>(&wave_speed_), sizeof wave_speed_);
  os.write(reinterpret_cast<const char*>(&bulk_density_), sizeof bulk_density_);
  if (!os) throw std::runtime_error("cannot write the checkpoint");
}

void SimpleShear::load(std::istream& is) {
  world_.load(is);
  if (!is.read(reinterpret_cast<char*>(displacement_.data()), sizeof(double) * 3) ||
      !is.read(reinterpret_cast<char*>(&initial_height_), sizeof initial_height_) || !is.read(reinterpret_cast<char*>(&stiffness_), sizeof stiffness_) ||
      !is.read(reinterpret_cast<char*>(&integral_speed_), sizeof integral_speed_) ||
      !is.read(reinterpret_cast<char*>(&shear_steps_), sizeof shear_steps_) || !is.read(reinterpret_cast<char*>(&servo_steps_), sizeof servo_steps_) ||
      !is.read(reinterpret_cast<char*>(&wave_speed_), sizeof wave_speed_) || !is.read(reinterpret_cast<char*>(&bulk_density_), sizeof bulk_density_))
    throw std::runtime_error("checkpoint truncated");
}

}  // namespace shearperm::dem
