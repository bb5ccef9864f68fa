#include "micro/shear_band.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace shearperm::micro {
namespace {

double at(const std::vector<double>& v, int k) { return v[static_cast<std::size_t>(k)]; }

/// Where the profile, walked from `from` in direction `step`, first drops below `level`
/// (interpolated between slab centres); the last slab's outer face when it never does.
double crossing(const Slabs& s, const std::vector<double>& v, int from, int step, double level) {
  int k = from;
  while (true) {
    const int next = k + step;
    if (next < 0 || next >= s.count) return step > 0 ? s.hi : s.lo;
    const double a = at(v, k), b = at(v, next);
    if (!std::isnan(b) && b < level) {
      const double f = std::isnan(a) || a == b ? 0.5 : (a - level) / (a - b);
      return s.centre(k) + step * f * s.width();
    }
    k = next;
  }
}

}  // namespace

Band locate_band(const Slabs& slabs, const std::vector<double>& rotation_increment, const std::vector<double>& strain_increment,
                 double mean_increment) {
  const int n = slabs.count;
  if (static_cast<int>(rotation_increment.size()) != n || static_cast<int>(strain_increment.size()) != n)
    throw std::invalid_argument("locate_band: one rotation and one strain value per slab");
  if (!(mean_increment > 0)) throw std::invalid_argument("locate_band: the mean strain increment must be positive");
  // centre: the largest |mean rotation| over three slabs (single slabs are noisy: the rotations'
  // scatter within the band is 5 times their mean, the paper's Sect. 3.1.2)
  Band b;
  double best = -1;
  for (int k = 0; k < n; ++k) {
    double sum = 0;
    int used = 0;
    for (int d = -1; d <= 1; ++d)
      if (k + d >= 0 && k + d < n && !std::isnan(at(rotation_increment, k + d))) sum += at(rotation_increment, k + d), ++used;
    if (used > 0 && std::abs(sum / used) > best) best = std::abs(sum / used), b.centre_slab = k;
  }
  if (best < 0) throw std::invalid_argument("locate_band: no slab holds grains");
  b.centre = slabs.centre(b.centre_slab);
  // the strain peak may sit a slab or two off the rotation peak: start the walk from the larger strain nearby
  int start = b.centre_slab;
  for (int d = -2; d <= 2; ++d)
    if (const int k = b.centre_slab + d; k >= 0 && k < n && !std::isnan(at(strain_increment, k)) &&
                                           (std::isnan(at(strain_increment, start)) || at(strain_increment, k) > at(strain_increment, start)))
      start = k;
  b.lower = crossing(slabs, strain_increment, start, -1, mean_increment);
  b.upper = crossing(slabs, strain_increment, start, +1, mean_increment);
  b.thickness = b.upper - b.lower;
  for (int k = 0; k < n; ++k)
    if (slabs.centre(k) >= b.lower && slabs.centre(k) <= b.upper && !std::isnan(at(strain_increment, k)))
      b.peak_strain_increment = std::max(b.peak_strain_increment, at(strain_increment, k));
  b.half_maximum_width = crossing(slabs, strain_increment, start, +1, 0.5 * b.peak_strain_increment) -
                         crossing(slabs, strain_increment, start, -1, 0.5 * b.peak_strain_increment);
  return b;
}

std::vector<UnitCell> paper_unit_cells(const Band& band, double x_centre, double z_centre, double size, double bottom_face, double top_face) {
  const double reach = 1.5 * size;  // the transition rows' outer faces lie 1.5 cells from the mid-plane
  if (band.centre - reach < bottom_face || band.centre + reach > top_face)
    throw std::invalid_argument("unit cells: the band's 3 rows of cells reach into a platen (band too close to it)");
  const double below = band.lower - bottom_face, above = top_face - band.upper;
  const double host_y = below >= above ? bottom_face + 0.5 * below : band.upper + 0.5 * above;
  if (std::max(below, above) < size) throw std::invalid_argument("unit cells: no room for host-matrix cells outside the band");
  std::vector<UnitCell> cells;
  const auto row = [&](const std::string& zone, double y) {
    for (int k = -1; k <= 1; ++k) cells.push_back({zone, Eigen::Vector3d(x_centre + k * size, y, z_centre), size});
  };
  row("shear band", band.centre);
  row("upper transition", band.centre + size);
  row("lower transition", band.centre - size);
  row("host matrix", host_y);
  return cells;
}

}  // namespace shearperm::micro
