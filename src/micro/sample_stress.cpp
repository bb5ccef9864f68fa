#include "micro/sample_stress.hpp"

#include "micro/stress.hpp"

namespace shearperm::micro {

Eigen::Matrix3d sample_stress(const std::vector<SampleContact>& contacts, double volume) {
  std::vector<ContactForce> forces;
  forces.reserve(contacts.size());
  for (const SampleContact& c : contacts) {
    const double share = (c.free_i ? c.ri : 0.0) / (c.ri + c.rj) + (c.free_j ? c.rj : 0.0) / (c.ri + c.rj);
    forces.push_back({share * c.branch, c.force});
  }
  return contact_stress(forces, volume);
}

}  // namespace shearperm::micro
