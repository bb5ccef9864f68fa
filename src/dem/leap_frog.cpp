#include "dem/leap_frog.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace shearperm::dem {

double rayleigh_step(const Particles& p, const std::vector<Material>& materials) {
  double step = 1e300;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Material& m = materials.at(static_cast<std::size_t>(p.material[i]));
    step = std::min(step, std::numbers::pi * p.radius[i] * std::sqrt(m.density / m.shear_modulus) / (0.1631 * m.poisson + 0.8766));
  }
  return step;
}

namespace leap_frog {

void start(Particles& p, std::vector<RigidBody>& bodies, double dt) {
  for (RigidBody& b : bodies) {
    Vec3 f = b.external_force;
    for (int m : b.members) f += p.force[static_cast<std::size_t>(m)];
    for (int a = 0; a < 3; ++a)
      if (!b.driven[a]) b.velocity[a] -= 0.5 * dt * f[a] / b.mass;
  }
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.motion[i] == Motion::free && p.body[i] < 0) {
      p.velocity[i] -= 0.5 * dt * p.force[i] / p.mass[i];
      p.angular_velocity[i] -= 0.5 * dt * p.torque[i] / p.inertia[i];
    }
}

void kick_and_drift(Particles& p, std::vector<RigidBody>& bodies, const shearperm::PeriodicBox& box, const Vec3& gravity, double mass_damping,
                    double dt, bool parallel, Energy& energy) {
  const std::size_t n = p.size();
  const double damp = 0.5 * mass_damping * dt;
  double mass_work = 0, external = 0;
  for (RigidBody& b : bodies) {
    b.contact_force = Vec3::Zero();
    for (int m : b.members) b.contact_force += p.force[static_cast<std::size_t>(m)];
    for (int a = 0; a < 3; ++a)
      if (!b.driven[a]) b.velocity[a] += dt * (b.contact_force[a] + b.external_force[a]) / b.mass;
    // drivers and the external force do work on the system: -(contact force) along driven axes
    for (int a = 0; a < 3; ++a)
      external += dt * b.velocity[a] * (b.driven[a] ? -b.contact_force[a] : b.external_force[a]);
  }
  // per-thread partial sums of the work terms, added in thread order (deterministic for a thread count)
  const int threads = omp_get_max_threads();
  std::vector<double> mass_part(static_cast<std::size_t>(threads), 0.0), external_part(static_cast<std::size_t>(threads), 0.0);
#pragma omp parallel if (parallel)
  {
    const auto tid = static_cast<std::size_t>(omp_get_thread_num());
    double mw = 0, ew = 0;
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (p.body[i] >= 0) {
        p.velocity[i] = bodies[static_cast<std::size_t>(p.body[i])].velocity;
        p.angular_velocity[i] = Vec3::Zero();
      } else if (p.motion[i] == Motion::fixed) {
        p.velocity[i] = Vec3::Zero(), p.angular_velocity[i] = Vec3::Zero();
      } else if (p.motion[i] == Motion::driven) {
        p.velocity[i] = p.driven_velocity[i], p.angular_velocity[i] = p.driven_angular_velocity[i];
        ew -= dt * (p.force[i].dot(p.velocity[i]) + p.torque[i].dot(p.angular_velocity[i]));
        ew += dt * (p.mass[i] * gravity).dot(p.velocity[i]);
      } else {
        // Eq. 1 by central differences: v+ = [(1 - α dt/2) v- + dt F/m] / (1 + α dt/2), α = C^m/m
        const Vec3 v_old = p.velocity[i];
        p.velocity[i] = ((1 - damp) * v_old + dt * p.force[i] / p.mass[i]) / (1 + damp);
        p.angular_velocity[i] += dt * p.torque[i] / p.inertia[i];  // Eq. 2 (sphere: I = 2/5 m r²)
        if (mass_damping != 0) mw += mass_damping * p.mass[i] * (0.5 * (v_old + p.velocity[i])).squaredNorm() * dt;
        ew += dt * (p.mass[i] * gravity).dot(0.5 * (v_old + p.velocity[i]));
      }
      p.position[i] = box.wrap(p.position[i] + dt * p.velocity[i]);  // drift with v(t_n + dt/2)
      p.rotation[i] += dt * p.angular_velocity[i];
    }
    mass_part[tid] = mw, external_part[tid] = ew;
  }
  for (int th = 0; th < threads; ++th) mass_work += mass_part[static_cast<std::size_t>(th)], external += external_part[static_cast<std::size_t>(th)];
  energy.mass_damping += mass_work;
  energy.external_work += external;
}

}  // namespace leap_frog
}  // namespace shearperm::dem
