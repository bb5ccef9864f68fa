#include "lbm/fluid_domain.hpp"

#include <stdexcept>

#include "lbm/d3q19.hpp"

namespace shearperm::lbm {

FluidDomain build_fluid_domain(const std::array<std::int64_t, 3>& n, const std::vector<std::uint8_t>& solid,
                               const std::array<bool, 3>& periodic, int open_axis) {
  if (static_cast<std::int64_t>(solid.size()) != n[0] * n[1] * n[2]) throw std::invalid_argument("mask size differs from dimensions");
  if (open_axis >= 0 && periodic[open_axis]) throw std::invalid_argument("the open (pressure) axis cannot be periodic");
  FluidDomain d;
  d.n = n;
  d.periodic = periodic;
  d.open_axis = open_axis;
  d.whole = n;
  std::vector<std::int64_t> node_of_voxel(solid.size(), -1);
  for (std::size_t v = 0; v < solid.size(); ++v)
    if (!solid[v]) {
      node_of_voxel[v] = static_cast<std::int64_t>(d.voxel_of_node.size());
      d.voxel_of_node.push_back(static_cast<std::int64_t>(v));
    }
  if (d.voxel_of_node.size() > static_cast<std::size_t>(INT32_MAX)) throw std::invalid_argument("more than 2^31 fluid nodes");
  const std::size_t nodes = d.nodes();
  d.upstream.assign(kQ * nodes, -1);
  for (std::size_t node = 0; node < nodes; ++node) {
    const std::int64_t v = d.voxel_of_node[node];
    const std::int64_t x[3] = {v % n[0], (v / n[0]) % n[1], v / (n[0] * n[1])};
    for (int q = 0; q < kQ; ++q) {
      std::int64_t y[3];
      bool inside = true, through_open_face = false;
      for (int a = 0; a < 3; ++a) {
        y[a] = x[a] - kC[q][a];
        if (y[a] < 0 || y[a] >= n[a]) {
          if (a == open_axis) {
            through_open_face = true;
            y[a] = y[a] < 0 ? 0 : n[a] - 1;  // the reference node on the face
          } else if (!periodic[a]) {
            inside = false;
          } else {
            y[a] = (y[a] + n[a]) % n[a];
          }
        }
      }
      if (!inside) continue;
      if (through_open_face) {
        const std::int64_t ref = node_of_voxel[static_cast<std::size_t>(y[0] + n[0] * (y[1] + n[1] * y[2]))];
        if (ref >= 0)
          d.open_links.push_back(OpenLink{static_cast<std::int32_t>(node), static_cast<std::int32_t>(ref), static_cast<std::uint8_t>(q),
                                          static_cast<std::uint8_t>(x[open_axis] - kC[q][open_axis] < 0 ? 0 : 1)});
        continue;
      }
      const std::int64_t up = node_of_voxel[static_cast<std::size_t>(y[0] + n[0] * (y[1] + n[1] * y[2]))];
      d.upstream[q * nodes + node] = static_cast<std::int32_t>(up);
    }
  }
  d.updated = d.interior = d.nodes();
  return d;
}

}  // namespace shearperm::lbm
