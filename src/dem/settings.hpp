#pragma once
// A World's run settings: time step, Verlet skin, damping, gravity and the contact law's options.
// Plain data; World's constructor checks them (and throws std::invalid_argument).
#include "dem/contact_law.hpp"
#include "dem/vec.hpp"

namespace shearperm::dem {

/// The mass in a contact's dashpot C = β √(m k_n): the pair's reduced mass, or the lighter one's.
enum class DampingMass { reduced, lighter };

/// How the force loop takes the grain pairs: one at a time, or W at a time (contact_lanes.hpp).
enum class ContactKernel { scalar, vector };

/// The Verlet skin when Settings::skin is 0, as a fraction of the smallest radius.
constexpr double kDefaultSkin = 0.2;

struct Settings {
  double dt = 0;            // s; 0: safety × the Rayleigh critical step
  double safety = 0.2;      // fraction of the Rayleigh step when dt is automatic
  double skin = 0;          // Verlet skin, m; 0: kDefaultSkin × the smallest radius (speed only: no result depends on it)
  double mass_damping = 0;  // C^m / m of Eq. 1, 1/s (paper: 0)
  Vec3 gravity = Vec3::Zero();
  TangentialModel tangential = TangentialModel::thornton_randall;
  DampingOptions damping;
  DampingMass damping_mass = DampingMass::reduced;
  bool record_contacts = true;  // keep per-pair first time, duration, maxima (summary.json)
  ContactKernel contact_kernel = ContactKernel::scalar;
  LaneIsa lane_isa = LaneIsa::automatic;  // the vector kernel's level (tests and benchmarks pick one)
};

}  // namespace shearperm::dem
