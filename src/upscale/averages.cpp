#include "upscale/averages.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace shearperm::upscale {

CellAverages cell_averages(const CellField& field, int axis) {
  if (axis < 0 || axis > 2) throw std::invalid_argument("cell_averages: axis must be 0, 1 or 2");
  const double n = static_cast<double>(field.k.size());
  double sum = 0, sum_log = 0, sum_inverse = 0, sum_compliance = 0;
  bool closed = false;
  for (const Eigen::Matrix3d& k : field.k) {
    const double kaa = k(axis, axis);
    sum += kaa;
    if (is_closed(k)) {
      closed = true;
      continue;
    }
    sum_log += std::log(kaa), sum_inverse += 1.0 / kaa;
    sum_compliance += k.inverse()(axis, axis);
  }
  CellAverages a;
  a.arithmetic = a.upper_bound = sum / n;
  a.geometric = closed ? 0.0 : std::exp(sum_log / n);
  a.harmonic = closed ? 0.0 : n / sum_inverse;
  a.lower_bound = closed ? 0.0 : n / sum_compliance;
  return a;
}

double band_anisotropy(double k_x, double k_y) {
  if (!(k_x > 0 && k_y > 0)) throw std::invalid_argument("band_anisotropy: k_x and k_y must be positive");
  return k_y / k_x;
}

}  // namespace shearperm::upscale
