#include "pipeline/rev.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace shearperm::pipeline {

std::vector<RevPoint> rev_curve(const lbm::PermeabilityResult& r, int points) {
  if (points < 1) throw std::invalid_argument("rev_curve: points must be at least 1");
  if (r.flow.node_dissipation.empty() || r.flow.node_dissipation.size() != r.voxel_of_node.size())
    throw std::invalid_argument("rev_curve: no dissipation field (the cell does not percolate)");
  const auto& n = r.n;
  std::vector<double> density(static_cast<std::size_t>(n[0] * n[1] * n[2]), 0.0);  // per voxel, 0 in the solid
  double total = 0;
  for (std::size_t node = 0; node < r.voxel_of_node.size(); ++node) {
    density[static_cast<std::size_t>(r.voxel_of_node[node])] = r.flow.node_dissipation[node];
    total += r.flow.node_dissipation[node];
  }
  const double cell_mean = total / static_cast<double>(density.size());
  const std::int64_t edge_max = std::min({n[0], n[1], n[2]});
  std::vector<RevPoint> out;
  for (int p = 1; p <= points; ++p) {
    const std::int64_t e = std::max<std::int64_t>(1, std::llround(static_cast<double>(edge_max) * p / points));
    std::int64_t lo[3];
    for (int a = 0; a < 3; ++a) lo[a] = (n[a] - e) / 2;
    double sum = 0;
    for (std::int64_t k = lo[2]; k < lo[2] + e; ++k)
      for (std::int64_t j = lo[1]; j < lo[1] + e; ++j)
        for (std::int64_t i = lo[0]; i < lo[0] + e; ++i) sum += density[static_cast<std::size_t>(i + n[0] * (j + n[1] * k))];
    const double mean = sum / static_cast<double>(e * e * e);
    out.push_back({e, static_cast<double>(e) / static_cast<double>(edge_max), cell_mean > 0 ? mean / cell_mean : 0.0});
  }
  return out;
}

}  // namespace shearperm::pipeline
