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
  update_stiffness();
}

double SimpleShear::platen_normal_stress() const { return world_.bodies()[kTop].contact_force[1] / area(); }
double SimpleShear::platen_shear_stress() const { return -world_.bodies()[kTop].contact_force[0] / area(); }

void SimpleShear::update_stiffness() {
  // K = Σ dF_n/dδ n_y² over the top platen's contacts with free grains; Hertz: dF/dδ = 3F/(2δ)
  const Particles& p = world_.particles();
  stiffness_ = 0;
  world_.contacts(contacts_);
  for (const World::Contact& c : contacts_) {
    const bool top_i = platen_[static_cast<std::size_t>(c.i)] == Platen::top, top_j = platen_[static_cast<std::size_t>(c.j)] == Platen::top;
    if (top_i == top_j) continue;
    const double reach = p.radius[world_.index_of(static_cast<std::size_t>(c.i))] + p.radius[world_.index_of(static_cast<std::size_t>(c.j))];
    const double overlap = reach - c.branch.norm();
    const double ny = c.branch[1] / c.branch.norm();
    if (overlap > 0 && c.normal_force > 0) stiffness_ += 1.5 * c.normal_force / overlap * ny * ny;
  }
}

void SimpleShear::apply_servo(double speed_x) {
  if (servo_steps_++ % settings_.stiffness_every == 0) update_stiffness();
  const double dt = world_.dt();
  const double cap = step_cap_;
  const double error = platen_normal_stress() - settings_.vertical_stress;  // > 0: too much load, move up
  // proportional part: a fraction α of the error per step; integral part: the steady speed a
  // dilating sample needs (a proportional servo alone lags a constant dilation rate by
  // v dt K / (α A), 6% of σ_yy on the small test scene)
  const double correction = stiffness_ > 0 ? error * area() / stiffness_ : -cap;
  integral_speed_ = std::clamp(integral_speed_ + settings_.servo_gain * settings_.integral_fraction * correction / dt, -cap / dt, cap / dt);
  const double dy = stiffness_ > 0 ? settings_.servo_gain * correction + integral_speed_ * dt : -cap;
  RigidBody& top = world_.bodies()[kTop];
  top.velocity = Vec3(speed_x, std::clamp(dy, -cap, cap) / dt, 0);
}

bool SimpleShear::settle(double tolerance, long hold, long max_steps) {
  long held = 0;
  for (long s = 0; s < max_steps && held < hold; ++s) {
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
  return held >= hold;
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
  if (!os) throw std::runtime_error("cannot write the checkpoint");
}

void SimpleShear::load(std::istream& is) {
  world_.load(is);
  if (!is.read(reinterpret_cast<char*>(displacement_.data()), sizeof(double) * 3) ||
      !is.read(reinterpret_cast<char*>(&initial_height_), sizeof initial_height_) || !is.read(reinterpret_cast<char*>(&stiffness_), sizeof stiffness_) ||
      !is.read(reinterpret_cast<char*>(&integral_speed_), sizeof integral_speed_) ||
      !is.read(reinterpret_cast<char*>(&shear_steps_), sizeof shear_steps_) || !is.read(reinterpret_cast<char*>(&servo_steps_), sizeof servo_steps_))
    throw std::runtime_error("checkpoint truncated");
}

}  // namespace shearperm::dem
