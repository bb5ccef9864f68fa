#pragma once
// The bodies a DEM World moves: spheres in structure-of-arrays (Particles), groups of them that
// translate as one rigid body (RigidBody, the shear test's platens) and rigid planes (Plane).
// Plain data; nothing here throws (World's constructor checks the values).
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem/vec.hpp"

namespace shearperm::dem {

enum class Motion : std::uint8_t { free, fixed, driven };

/// Time levels (leap_frog.hpp): positions, forces at t_n; velocities at t_n - dt/2.
struct Particles {
  std::vector<Vec3> position, velocity, angular_velocity;  // velocities: see the time levels above
  std::vector<Vec3> force, torque;                          // at t_n
  std::vector<Vec3> rotation;                               // ∫ω dt, rad (for rotation profiles)
  std::vector<double> radius, mass, inertia;
  std::vector<int> material;
  std::vector<Motion> motion;
  std::vector<Vec3> driven_velocity, driven_angular_velocity;  // used when motion == driven
  std::vector<int> body;                                       // rigid body index, or -1

  std::size_t size() const { return radius.size(); }
  /// Appends a sphere of `density`; motion free, at rest, in no body.
  void add(const Vec3& x, double r, int material_index, double density);
};

/// Whether grains i and j belong to one rigid body (such grains do not interact).
inline bool same_body(const Particles& p, std::size_t i, std::size_t j) { return p.body[i] >= 0 && p.body[i] == p.body[j]; }

/// A group of particles moving as one translating rigid body (the platens of a shear test). Along
/// an axis with `driven[a]` its velocity is prescribed; along the others it obeys the summed contact
/// force plus `external_force` over its total mass.
struct RigidBody {
  std::vector<int> members;
  Vec3 velocity = Vec3::Zero();  // at t_n - dt/2, or the prescribed value along driven axes
  std::array<bool, 3> driven{true, true, true};
  Vec3 external_force = Vec3::Zero();
  Vec3 contact_force = Vec3::Zero();  // Σ over members at t_n (output)
  double mass = 0;
};

struct Plane {
  int material = 0;
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3(0, 0, 1);  // unit; the side particles stay on
};

}  // namespace shearperm::dem
