#pragma once
// The shear stage of the paper's test (Sect. 2.1.2, Fig. 2): the y-periodicity of a compacted
// assembly is broken, the grains of thin bottom and top slabs become two rigid platens of
// conforming spheres, the bottom platen is fixed, the top one moves along x at a constant speed
// while a servo moves it along y to hold σ_yy, with x and z periodic at fixed widths.
//
// Strain: ε_xy = u_x / H0, the top platen's x displacement over the height at the start of shear
// (the engineering shear strain, as the paper's). Height H = H0 + u_y, the distance between the
// inner faces of the two slabs (each of thickness t measured from the compacted cell's faces).
//
// Servo (Itasca PFC's wall servo): each step the platen moves by Δy = α (σ - σ*) A / K, K the summed
// normal stiffness of its contacts projected on y, so that a fraction α of the stress error would go
// in one step if the grains stood still, plus an integral term (PI control) that supplies the steady
// speed of a dilating sample; |Δy| is capped at 1% of the smallest radius per step.
#include <array>
#include <iosfwd>
#include <vector>

#include "dem/world.hpp"

namespace shearperm::dem {

struct ShearSettings {
  double vertical_stress = 416e3;  // σ_yy held on the top platen, Pa (compression positive)
  double platen_thickness = 0;     // m, each slab (centres within it belong to the platen)
  double shear_rate = 0;           // engineering γ̇, 1/s
  double ramp_strain = 2e-3;       // the platen speed rises linearly over the time to this strain
  double servo_gain = 0.2;         // α above, in (0, 1)
  double integral_fraction = 0.01; // integral action: α × this of the error's correction per step accumulates as speed
  long stiffness_every = 20;       // steps between updates of the platen's contact stiffness K
};

enum class Platen : std::uint8_t { none = 0, bottom = 1, top = 2 };

class SimpleShear {
 public:
  /// `grains`: a compacted assembly in `cell` (periodic along x, y, z; positions wrapped into it).
  /// Throws std::invalid_argument for a cell not periodic in all three axes, a platen thickness not
  /// in (0, L_y/4], stress or rate <= 0, a gain outside (0, 1), or a slab with no grain.
  SimpleShear(const Particles& grains, std::vector<Material> materials, const PeriodicBox& cell, Settings settings, const ShearSettings& shear);

  /// Servo only, the top platen at rest along x, until σ_yy has stayed within `tolerance` for
  /// `hold` steps or `max_steps` have passed; returns whether it held.
  bool settle(double tolerance, long hold, long max_steps);
  /// One step of shear: the platen speed (ramped), the servo, World::step.
  void step();

  double strain() const { return displacement_[0] / initial_height_; }
  double height() const { return initial_height_ + displacement_[1]; }
  double initial_height() const { return initial_height_; }
  double area() const { return cell_.length(0) * cell_.length(2); }
  /// y of the bottom platen's inner face (fixed) and of the top one's (moves with u_y).
  double bottom_face() const { return cell_.lo[1] + settings_.platen_thickness; }
  double top_face() const { return bottom_face() + height(); }
  /// σ_yy and σ_xy on the top platen, F/A from the grains' forces on it (compression positive;
  /// σ_xy > 0 when the grains resist the +x motion).
  double platen_normal_stress() const;
  double platen_shear_stress() const;
  /// Which platen the particle (original numbering) belongs to.
  Platen platen_of(std::size_t original) const { return platen_[original]; }
  std::size_t free_grains() const { return free_grains_; }
  const World& world() const { return world_; }
  World& world() { return world_; }
  const ShearSettings& settings() const { return settings_; }
  long shear_steps() const { return shear_steps_; }

  /// World state and the driver's own (displacements, stiffness, step counters).
  void save(std::ostream& os) const;
  void load(std::istream& is);

 private:
  void update_stiffness();
  void apply_servo(double speed_x);

  PeriodicBox cell_;
  ShearSettings settings_;
  std::vector<Platen> platen_;  // by original index
  World world_;
  double initial_height_ = 0;
  double step_cap_ = 0;         // largest platen move per step: 1% of the smallest radius
  std::size_t free_grains_ = 0;  // grains in neither platen
  Vec3 displacement_ = Vec3::Zero();  // of the top platen since the start of shear
  double stiffness_ = 0;              // K, N/m
  std::vector<World::Contact> contacts_;  // update_stiffness' buffer, refilled (its capacity kept: no page faults)
  double integral_speed_ = 0;         // m/s, the servo's integral term
  long shear_steps_ = 0, servo_steps_ = 0;
};

}  // namespace shearperm::dem
