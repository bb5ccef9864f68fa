#include "voxel/periodic_images.hpp"

#include <cmath>

#include "core/error.hpp"

namespace shearperm::voxel {
namespace {

/// Shift counts n (shift = n·L) for which [c - r, c + r] + n·L meets [lo, hi].
std::array<long, 2> shift_range(double c, double r, double lo, double hi, bool periodic, double length) {
  if (!periodic) {
    if (c + r < lo || c - r > hi) return {1, 0};  // empty
    return {0, 0};
  }
  return {static_cast<long>(std::ceil((lo - (c + r)) / length)), static_cast<long>(std::floor((hi - (c - r)) / length))};
}

}  // namespace

std::vector<Sphere> spheres_meeting_box(const std::vector<Sphere>& spheres, const Box& box,
                                        const std::array<bool, 3>& periodic, const Box& cell) {
  std::array<double, 3> length{};
  for (int a = 0; a < 3; ++a) {
    length[a] = cell.length(a);
    if (periodic[a] && !(length[a] > 0))
      throw InputError("periodic axis " + std::string(1, static_cast<char>('x' + a)) + " has a cell length <= 0",
                       "give the DEM cell with --cell or the '# box:' line of the particle file");
  }
  std::vector<Sphere> out;
  out.reserve(spheres.size());
  for (const Sphere& s : spheres) {
    const double c[3] = {s.x, s.y, s.z};
    std::array<std::array<long, 2>, 3> n{};
    bool empty = false;
    for (int a = 0; a < 3; ++a) {
      n[a] = shift_range(c[a], s.r, box.lo[a], box.hi[a], periodic[a], length[a]);
      empty = empty || n[a][0] > n[a][1];
    }
    if (empty) continue;
    for (long nx = n[0][0]; nx <= n[0][1]; ++nx)
      for (long ny = n[1][0]; ny <= n[1][1]; ++ny)
        for (long nz = n[2][0]; nz <= n[2][1]; ++nz)
          out.push_back(Sphere{s.x + static_cast<double>(nx) * length[0], s.y + static_cast<double>(ny) * length[1],
                               s.z + static_cast<double>(nz) * length[2], s.r});
  }
  return out;
}

}  // namespace shearperm::voxel
