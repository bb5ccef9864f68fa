#include "voxel/geometry.hpp"

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "core/error.hpp"

namespace shearperm::voxel {

VoxelGrid grid_for_box(const Box& box, double dx) {
  if (!(dx > 0)) throw InputError(fmt::format("voxel size {} is not positive", dx), "pass --voxel DX with DX > 0 (metres)");
  VoxelGrid g;
  g.dx = dx;
  static const char* names = "xyz";
  for (int a = 0; a < 3; ++a) {
    const double length = box.length(a);
    if (!(length > 0))
      throw InputError(fmt::format("box is empty along {} ({} to {})", names[a], box.lo[a], box.hi[a]),
                       "give --box x0,y0,z0,x1,y1,z1 with x1>x0, y1>y0, z1>z0");
    const double cells = length / dx;
    const double whole = std::round(cells);
    if (whole < 1 || std::abs(cells - whole) > 1e-6 * whole)
      throw InputError(fmt::format("box length {} along {} is {} voxels of {}, not a whole number", length, names[a], cells, dx),
                       "choose a box that is a multiple of the voxel size");
    g.n[a] = static_cast<std::int64_t>(whole);
    g.origin[a] = box.lo[a];
  }
  return g;
}

}  // namespace shearperm::voxel
