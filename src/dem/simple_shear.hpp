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
// Two servo laws move the top platen along y to hold σ_yy; |Δy| is capped at 1% of the smallest
// radius per step in both.
//  - impedance (the default): the platen is an absorbing (viscous) boundary in physical time,
//    v_y = (σ - σ*) / Z + v_I with Z = f ρ_b c_p the packing's P-wave impedance (Lysmer & Kuhlemeyer
//    1969, J. Eng. Mech. Div. 95: a dashpot of ρc per area reflects no normally incident wave), and
//    an integral speed dv_I/dt = (σ - σ*) / (Z T_i) that supplies a dilating sample's steady speed,
//    T_i = n round trips 2H/c_p. c_p = √(M/ρ_b) from the Voigt (affine) constrained modulus of the
//    free grains' contacts, M = (1/V) Σ k_n l² n_y⁴ (k_n = dF/dδ), ρ_b their mass over V = A H.
//    Settling and shear then take the same physical time at every step size.
//  - step_fraction (Itasca PFC's wall servo, the law before): each step the platen moves by
//    Δy = α (σ - σ*) A / K, K the summed normal stiffness of its contacts projected on y, plus an
//    integral term; a fraction α of the error goes per step, faster than the sample's waves can
//    answer, so the platen is held at σ* (a pressure-release boundary), from which the sample's
//    compression waves reflect whole.
#include <array>
#include <cstdint>
#include <iosfwd>
#include <vector>

#include "dem/world.hpp"

namespace shearperm::dem {

enum class ServoLaw : std::uint8_t { impedance, step_fraction };
/// The law's name in scene files and records: "impedance" or "step_fraction".
inline const char* name_of(ServoLaw law) { return law == ServoLaw::impedance ? "impedance" : "step_fraction"; }

struct ShearSettings {
  double vertical_stress = 416e3;  // σ_yy held on the top platen, Pa (compression positive)
  double platen_thickness = 0;     // m, each slab (centres within it belong to the platen)
  double shear_rate = 0;           // engineering γ̇, 1/s
  double ramp_strain = 2e-3;       // the platen speed rises linearly over the time to this strain
  ServoLaw servo = ServoLaw::impedance;
  double impedance_factor = 1;     // impedance: f above (Z = f ρ_b c_p), > 0
  double integral_round_trips = 0.5; // impedance: n above (T_i = n 2H/c_p), > 0
  double servo_gain = 0.2;         // step_fraction: α above, in (0, 1)
  double integral_fraction = 0.01; // step_fraction: α × this of the error's correction per step accumulates as speed
  long stiffness_every = 20;       // steps between updates of K, M and ρ_b
};

/// What settle() reached: whether σ_yy held, its last relative error and the physical time waited.
struct SettleResult {
  bool held = false;
  double error = 0;  // σ_yy / σ* - 1 at the last step
  double time = 0;   // s
  long steps = 0;
};

enum class Platen : std::uint8_t { none = 0, bottom = 1, top = 2 };

class SimpleShear {
 public:
  /// `grains`: a compacted assembly in `cell` (periodic along x, y, z; positions wrapped into it).
  /// Throws std::invalid_argument for a cell not periodic in all three axes, a platen thickness not
  /// in (0, L_y/4], stress or rate <= 0, a gain outside (0, 1), an impedance factor or round-trip
  /// count <= 0, a slab with no grain, or an impedance servo that cannot settle at this step (the
  /// platen's per-step correction K dt / (A Z) >= 1: it would overshoot every step).
  SimpleShear(const Particles& grains, std::vector<Material> materials, const PeriodicBox& cell, Settings settings, const ShearSettings& shear);

  /// Servo only, the top platen at rest along x, until σ_yy has stayed within `tolerance` for
  /// `hold` steps or `max_steps` have passed.
  SettleResult settle(double tolerance, long hold, long max_steps);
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
  /// The packing's P-wave speed c_p = √(M/ρ_b) (m/s) and impedance ρ_b c_p (Pa s/m) at the last update.
  double wave_speed() const { return wave_speed_; }
  double impedance() const { return bulk_density_ * wave_speed_; }
  /// The servo's viscous impedance Z (Pa s/m): f ρ_b c_p for the impedance law; K dt / (α A), what
  /// the proportional part amounts to, for step_fraction.
  double servo_impedance() const;

  /// World state and the driver's own (displacements, stiffness, step counters).
  void save(std::ostream& os) const;
  void load(std::istream& is);

 private:
  void update_stiffness();
  void apply_servo(double speed_x);
  double servo_speed(double error);  // m/s along y for the stress error σ - σ* (Pa)

  PeriodicBox cell_;
  ShearSettings settings_;
  std::vector<Platen> platen_;  // by original index
  World world_;
  double initial_height_ = 0;
  double step_cap_ = 0;         // largest platen move per step: 1% of the smallest radius
  std::size_t free_grains_ = 0;  // grains in neither platen
  Vec3 displacement_ = Vec3::Zero();  // of the top platen since the start of shear
  double stiffness_ = 0;              // K, N/m
  double free_mass_ = 0;                       // kg, of the grains in neither platen (fixed)
  double wave_speed_ = 0, bulk_density_ = 0;  // c_p (m/s) and ρ_b (kg/m³) of the free grains
  std::vector<World::Contact> contacts_;  // update_stiffness' buffer, refilled (its capacity kept: no page faults)
  double integral_speed_ = 0;         // m/s, the servo's integral term
  long shear_steps_ = 0, servo_steps_ = 0;
};

}  // namespace shearperm::dem
