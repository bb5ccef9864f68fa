#pragma once
// Shear-band location from height profiles (the paper's Sect. 3.1.2 and 3.2): the centre where the
// grains rotate most (slab means of the rotation increment about z, smoothed over three slabs), the
// edges where the local shear strain increment falls below the assembly's mean increment (the band
// strains more than the bulk), and the paper's 12 unit cells of Table 1 mapped onto the assembly.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "micro/profiles.hpp"

namespace shearperm::micro {

struct Band {
  double centre = 0;                // coordinate of the band mid-plane, m
  double lower = 0, upper = 0;      // edges: Δε_xy crosses the assembly mean increment
  double thickness = 0;             // upper - lower
  double half_maximum_width = 0;    // width where Δε_xy exceeds half its peak (a second measure)
  double peak_strain_increment = 0; // the largest Δε_xy inside the band
  int centre_slab = 0;
};

/// `rotation_increment` and `strain_increment`: one value per slab (NaN allowed); `mean_increment`:
/// the assembly's strain increment over the same interval (> 0). Throws std::invalid_argument for
/// sizes that do not match the slabs or a non-positive mean increment.
Band locate_band(const Slabs& slabs, const std::vector<double>& rotation_increment, const std::vector<double>& strain_increment,
                 double mean_increment);

struct UnitCell {
  std::string zone;  // "shear band", "upper transition", "lower transition", "host matrix"
  Eigen::Vector3d centre;
  double size = 0;   // edge of the cube, m
};

/// The paper's Table 1 on this assembly: three cells along x (x_centre, ±size) at each of the band
/// mid-plane, the upper and lower transition (±size from it) and the host matrix; z = z_centre.
/// The host row sits half-way between the band edge and the platen face on the side with more
/// room (the paper's is at y = 20 mm, 70 mm below its band). Throws std::invalid_argument when
/// either the band or the host cells would reach into a platen.
std::vector<UnitCell> paper_unit_cells(const Band& band, double x_centre, double z_centre, double size, double bottom_face, double top_face);

}  // namespace shearperm::micro
