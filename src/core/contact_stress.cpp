#include "core/contact_stress.hpp"

#include <stdexcept>

namespace shearperm {

Eigen::Matrix3d contact_stress(const std::vector<BranchForce>& contacts, double volume) {
  return contact_stress(contacts, volume, [](const BranchForce& c) { return c.branch; }, [](const BranchForce& c) { return c.force; });
}

}  // namespace shearperm
