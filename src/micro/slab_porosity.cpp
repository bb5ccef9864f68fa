#include "micro/slab_porosity.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace shearperm::micro {

double sphere_slab_volume(double centre, double radius, double lo, double hi) {
  const double a = std::clamp(lo - centre, -radius, radius), b = std::clamp(hi - centre, -radius, radius);
  if (b <= a) return 0;
  return std::numbers::pi * (radius * radius * (b - a) - (b * b * b - a * a * a) / 3.0);
}

std::vector<double> slab_porosity(const std::vector<Sphere>& spheres, int axis, double lo, double hi, int slabs, double area,
                                  const PeriodicBox& box) {
  if (slabs < 1 || !(hi > lo) || !(area > 0) || axis < 0 || axis > 2) throw std::invalid_argument("slab_porosity: bad slabs, range or area");
  const double h = (hi - lo) / slabs;
  std::vector<double> solid(static_cast<std::size_t>(slabs), 0.0);
  const double period = box.periodic[axis] ? box.length(axis) : 0.0;
  for (const Sphere& s : spheres)
    for (int image = -1; image <= 1; ++image) {
      if (image != 0 && period == 0.0) continue;  // (a ±0.0 shift would count the sphere three times)
      const double c = s.centre[axis] + image * period;
      const int first = std::max(0, static_cast<int>(std::floor((c - s.radius - lo) / h)));
      const int last = std::min(slabs - 1, static_cast<int>(std::floor((c + s.radius - lo) / h)));
      for (int k = first; k <= last; ++k) solid[static_cast<std::size_t>(k)] += sphere_slab_volume(c, s.radius, lo + k * h, lo + (k + 1) * h);
    }
  std::vector<double> porosity(static_cast<std::size_t>(slabs));
  for (int k = 0; k < slabs; ++k) porosity[static_cast<std::size_t>(k)] = 1.0 - solid[static_cast<std::size_t>(k)] / (h * area);
  return porosity;
}

}  // namespace shearperm::micro
