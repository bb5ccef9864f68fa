#pragma once
// The paper's Eq. 3 over a sample bounded by platens: σ = (1/V_Ω) Σ f l, summed grain by grain over
// the free grains (Bagi 1996). Each grain's share of a branch runs from its centre to the contact
// point, so a free-free pair adds its whole branch and a grain-platen pair only the free grain's
// part (the platens lie outside V_Ω = A H).
#include <vector>

#include <Eigen/Core>

namespace shearperm::micro {

struct SampleContact {
  Eigen::Vector3d branch;  // from the centre of i to that of j, m
  Eigen::Vector3d force;   // on j, N
  double ri = 0, rj = 0;   // radii, m
  bool free_i = true, free_j = true;  // false: a platen grain
};

/// Eq. 3 with the free grains' shares of each branch over `volume` (m³); compression positive.
/// Throws std::invalid_argument for volume <= 0.
Eigen::Matrix3d sample_stress(const std::vector<SampleContact>& contacts, double volume);

/// -σ_xy/σ_yy (0 when σ_yy is 0): σ_xy < 0 (compression positive) resists the +x motion of the top.
inline double stress_ratio(const Eigen::Matrix3d& s) { return s(1, 1) != 0 ? -s(0, 1) / s(1, 1) : 0.0; }

}  // namespace shearperm::micro
