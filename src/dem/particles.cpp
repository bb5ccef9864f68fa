#include "dem/particles.hpp"

#include <numbers>

namespace shearperm::dem {

void Particles::add(const Vec3& x, double r, int material_index, double density) {
  position.push_back(x);
  velocity.push_back(Vec3::Zero());
  angular_velocity.push_back(Vec3::Zero());
  force.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
  rotation.push_back(Vec3::Zero());
  radius.push_back(r);
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  mass.push_back(m);
  inertia.push_back(0.4 * m * r * r);  // solid sphere: I = 2/5 m r²
  material.push_back(material_index);
  motion.push_back(Motion::free);
  driven_velocity.push_back(Vec3::Zero());
  driven_angular_velocity.push_back(Vec3::Zero());
  body.push_back(-1);
}

}  // namespace shearperm::dem
