#pragma once
// Averages of the cells' permeabilities along one axis (the paper's Eqs. 16-17) and the Wiener
// bounds every effective permeability with no-flow sides must lie between.
#include <vector>

#include "upscale/cell_field.hpp"

namespace shearperm::upscale {

struct CellAverages {
  double arithmetic = 0;  // Eq. 16: mean of k_aa (equal cell volumes)
  double geometric = 0;   // Eq. 17: exp(mean ln k_aa); 0 when a cell is closed
  double harmonic = 0;    // 1 / mean(1 / k_aa); 0 when a cell is closed
  // Wiener bounds on k_eff along the axis (Wiener 1912; for tensors by the two variational
  // principles with a linear pressure and a uniform flux as trial fields): mean of k_aa above,
  // 1 / mean of (K^-1)_aa below. For diagonal tensors they are the arithmetic and harmonic means.
  double upper_bound = 0;
  double lower_bound = 0;
};

/// The averages of `field` along `axis` (0, 1, 2). Throws std::invalid_argument for another axis.
CellAverages cell_averages(const CellField& field, int axis);

/// The anisotropy of one cell's permeability: k normal to the band over k parallel to it, k_y / k_x
/// for a band in the x-z plane. Throws std::invalid_argument when either is not positive.
double band_anisotropy(double k_x, double k_y);

}  // namespace shearperm::upscale
