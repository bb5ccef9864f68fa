#pragma once
// Height profiles of a sheared assembly in equal slabs along one axis (the paper's Fig. 8): slab
// means of any per-grain quantity, the local shear strain increment from the slab means of the
// grains' displacements, and the slab stress of Eq. 3 from the contacts whose midpoint lies in the slab.
#include <vector>

#include <Eigen/Core>

#include "micro/stress.hpp"

namespace shearperm::micro {

struct Slabs {
  double lo = 0, hi = 0;
  int count = 1;
  double width() const { return (hi - lo) / count; }
  double centre(int k) const { return lo + (k + 0.5) * width(); }
  /// The slab holding y, or -1 outside [lo, hi).
  int of(double y) const;
};

/// Mean of value[g] over the grains g whose coordinate coord[g] falls in each slab; NaN where a slab
/// holds none. Throws std::invalid_argument for sizes that differ, count < 1 or hi <= lo.
std::vector<double> slab_mean(const Slabs& slabs, const std::vector<double>& coord, const std::vector<double>& value);

/// Local engineering shear strain increment Δε_xy = d<Δu_x>/dy from slab means of the x displacement
/// (centred differences inside, one-sided at the ends; NaN slabs are bridged linearly).
std::vector<double> strain_increment(const Slabs& slabs, const std::vector<double>& mean_displacement);

struct SlabContact {
  ContactForce contact;
  double midpoint = 0;  // coordinate of the contact point along the profile axis
};

/// Eq. 3 in each slab over its contacts, over the slab volume width × area.
std::vector<Eigen::Matrix3d> slab_stress(const Slabs& slabs, const std::vector<SlabContact>& contacts, double area);

}  // namespace shearperm::micro
