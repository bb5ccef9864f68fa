#include "core/contact_stress.hpp"

#include <stdexcept>

namespace shearperm {

Eigen::Matrix3d contact_stress(const std::vector<BranchForce>& contacts, double volume) {
  if (!(volume > 0)) throw std::invalid_argument("the assembly volume must be positive");
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  for (const BranchForce& c : contacts) s += c.force * c.branch.transpose();  // f_i l_j
  return s / volume;
}

}  // namespace shearperm
