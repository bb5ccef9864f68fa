#pragma once
// The time integrator of a World: leap-frog central differences for translation and rotation
// (the paper's Eqs. 1-2; LAMMPS's velocity Verlet in its kick-drift form), and the Rayleigh
// critical step that bounds its time step. Nothing here throws.
//
// Time levels: positions and forces at t_n; the stored velocities at t_n - dt/2. kick_and_drift
// takes v to t_n + dt/2 with F_n (kick) and x to t_n + dt with it (drift);
// synchronized_velocity gives v(t_n) = v(t_n - dt/2) + (dt/2) F_n/m for output and energies.
#include <cstddef>
#include <vector>

#include "core/periodic_box.hpp"
#include "dem/energy.hpp"
#include "dem/material.hpp"
#include "dem/particles.hpp"
#include "dem/vec.hpp"

namespace shearperm::dem {

/// The Rayleigh-wave critical step of the smallest sphere (Thornton & Randall 1988; Li et al. 2005):
/// π R √(ρ/G) / (0.1631 ν + 0.8766), minimum over the particles' materials.
double rayleigh_step(const Particles& p, const std::vector<Material>& materials);

namespace leap_frog {

/// The scheme's start from v(0) and F(0): v(-dt/2) = v(0) - (dt/2) F(0)/m, for free grains and for
/// the rigid bodies along their free axes.
void start(Particles& p, std::vector<RigidBody>& bodies, double dt);

/// One step: bodies and grains kicked with F_n (prescribed velocities for driven and fixed ones,
/// mass damping `mass_damping` = C^m/m, 1/s), then drifted and wrapped into `box`. The work of
/// mass damping, drivers and gravity is added to `energy`. Over threads when `parallel`, the
/// threads' work sums added in thread order.
void kick_and_drift(Particles& p, std::vector<RigidBody>& bodies, const shearperm::PeriodicBox& box, const Vec3& gravity, double mass_damping,
                    double dt, bool parallel, Energy& energy);

/// Grain i's velocity at t_n (free grains; the others' velocities are prescribed).
inline Vec3 synchronized_velocity(const Particles& p, std::size_t i, double dt) {
  if (p.body[i] >= 0 || p.motion[i] != Motion::free) return p.velocity[i];
  return p.velocity[i] + 0.5 * dt * p.force[i] / p.mass[i];
}

inline Vec3 synchronized_angular_velocity(const Particles& p, std::size_t i, double dt) {
  if (p.body[i] >= 0 || p.motion[i] != Motion::free) return p.angular_velocity[i];
  return p.angular_velocity[i] + 0.5 * dt * p.torque[i] / p.inertia[i];
}

/// Grain i's kinetic energy at t_n (translation + rotation, synchronized velocities; 0 if fixed).
inline double kinetic_energy(const Particles& p, std::size_t i, double dt) {
  if (p.motion[i] == Motion::fixed) return 0.0;
  return 0.5 * p.mass[i] * synchronized_velocity(p, i, dt).squaredNorm() + 0.5 * p.inertia[i] * synchronized_angular_velocity(p, i, dt).squaredNorm();
}

}  // namespace leap_frog
}  // namespace shearperm::dem
