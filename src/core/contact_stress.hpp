#pragma once
// Homogenized stress of a granular assembly, the paper's Eq. 3 (Christoffersen, Mehrabadi &
// Nemat-Nasser 1981): σ_ij = (1/V) Σ_contacts f_i l_j, f the contact force on the grain at the end
// of the branch vector l (from one centre to the other), V the assembly volume. Compression is
// positive (the soil-mechanics convention, as the paper's 416 kPa): a pair pushing apart gives f
// parallel to l and a positive σ along l. In core: the DEM's compaction servo and the
// homogenization of src/micro both evaluate it.
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

namespace shearperm {

struct BranchForce {
  Eigen::Vector3d branch;  // from grain a to grain b, m
  Eigen::Vector3d force;   // on grain b, N
};

/// Throws std::invalid_argument for volume <= 0.
Eigen::Matrix3d contact_stress(const std::vector<BranchForce>& contacts, double volume);

/// The same over any contacts `c`, read through `branch(c)` and `force(c)` (no copy into
/// BranchForce): the terms are summed in the range's order, as above.
template <class Contacts, class Branch, class Force>
Eigen::Matrix3d contact_stress(const Contacts& contacts, double volume, const Branch& branch, const Force& force);

/// Mean stress (σ_xx + σ_yy + σ_zz)/3.
inline double mean_stress(const Eigen::Matrix3d& s) { return s.trace() / 3.0; }

template <class Contacts, class Branch, class Force>
Eigen::Matrix3d contact_stress(const Contacts& contacts, double volume, const Branch& branch, const Force& force) {
  if (!(volume > 0)) throw std::invalid_argument("the assembly volume must be positive");
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  for (const auto& c : contacts) s += force(c) * branch(c).transpose();  // f_i l_j
  return s / volume;
}

}  // namespace shearperm
