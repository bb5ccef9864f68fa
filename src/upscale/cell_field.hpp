#pragma once
// A box of unit cells, each with a constant permeability tensor: the input of the upscaling stage
// (the paper's Sect. 3.3, Figs. 14-16). Cells are numbered x fastest: i + nx (j + ny k).
#include <array>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace shearperm::upscale {

struct CellField {
  std::array<int, 3> cells{1, 1, 1};            // nx, ny, nz
  Eigen::Vector3d cell_size{1.0, 1.0, 1.0};     // m
  std::vector<Eigen::Matrix3d> k;               // m², one symmetric tensor per cell

  std::size_t count() const { return static_cast<std::size_t>(cells[0]) * cells[1] * cells[2]; }
  std::size_t index(int i, int j, int l) const { return static_cast<std::size_t>(i) + cells[0] * (static_cast<std::size_t>(j) + cells[1] * l); }
};

/// A homogeneous field of `cells` cells of size `cell_size`, every one with tensor `k`.
CellField uniform_field(std::array<int, 3> cells, const Eigen::Vector3d& cell_size, const Eigen::Matrix3d& k);

/// Checks `field` and throws InputError(source, ...) on the first problem: counts that are not
/// positive or do not match the cells, a cell size that is not positive and finite, a tensor that is
/// not finite, not symmetric, or neither exactly zero (a closed cell) nor positive definite.
void validate(const CellField& field, const std::string& source);

/// True when the tensor is exactly zero: a cell no flow enters.
inline bool is_closed(const Eigen::Matrix3d& k) { return (k.array() == 0.0).all(); }

}  // namespace shearperm::upscale
