#include "upscale/cell_field.hpp"

#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"

namespace shearperm::upscale {

CellField uniform_field(std::array<int, 3> cells, const Eigen::Vector3d& cell_size, const Eigen::Matrix3d& k) {
  CellField f;
  f.cells = cells, f.cell_size = cell_size;
  f.k.assign(f.count(), k);
  return f;
}

void validate(const CellField& field, const std::string& source) {
  for (int a = 0; a < 3; ++a) {
    if (field.cells[a] < 1) throw InputError(source, 0, fmt::format("cells[{}] = {} is not a positive count", a, field.cells[a]), "give [nx, ny, nz] >= 1");
    if (!(std::isfinite(field.cell_size[a]) && field.cell_size[a] > 0))
      throw InputError(source, 0, fmt::format("cell_size[{}] = {} is not a positive length", a, field.cell_size[a]), "give the cell edges in metres");
  }
  if (field.k.size() != field.count())
    throw InputError(source, 0, fmt::format("{} permeabilities for {} x {} x {} = {} cells", field.k.size(), field.cells[0], field.cells[1], field.cells[2], field.count()),
                     "give one entry per cell, x fastest");
  for (std::size_t c = 0; c < field.k.size(); ++c) {
    const Eigen::Matrix3d& k = field.k[c];
    if (!k.allFinite()) throw InputError(source, 0, fmt::format("k[{}] is not finite", c), "give permeabilities in m² as finite numbers");
    if (is_closed(k)) continue;
    if ((k - k.transpose()).cwiseAbs().maxCoeff() > 1e-12 * k.cwiseAbs().maxCoeff())
      throw InputError(source, 0, fmt::format("k[{}] is not symmetric", c), "give the six components xx, yy, zz, xy, yz, xz");
    // positive definite: every eigenvalue above zero (a negative or zero diagonal entry, or a
    // semi-definite tensor, fails here)
    const bool definite = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(k).eigenvalues().minCoeff() > 0;
    if (!definite)
      throw InputError(source, 0, fmt::format("k[{}] is neither zero nor positive definite (a negative or zero component, or a tensor with a non-positive eigenvalue)", c),
                       "give k >= 0 per cell: all components zero for a closed cell, else a symmetric positive-definite tensor");
  }
}

}  // namespace shearperm::upscale
