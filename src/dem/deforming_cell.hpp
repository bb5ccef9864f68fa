#pragma once
// The periodic cell's prescribed deformation (LAMMPS's fix deform with remap x; the compaction of
// packing.cpp strains the cell): a strain rate per periodic axis, by which each step scales the
// cell and every position about box.lo by 1 + rate·dt (an affine map, diagonal velocity gradient;
// the grains' velocities stay the fluctuations about it), and the work that map does on the
// contacts. set_rate throws std::invalid_argument for a rate along a non-periodic axis.
#include <vector>

#include "core/periodic_box.hpp"
#include "dem/vec.hpp"

namespace shearperm::dem {

class DeformingCell {
 public:
  /// Throws std::invalid_argument when `rate` (1/s per axis, < 0 shrinks) strains a non-periodic axis of `box`.
  void set_rate(const Vec3& rate, const shearperm::PeriodicBox& box);
  /// The rate as stored, unchecked (a checkpoint's).
  void restore_rate(const Vec3& rate) { rate_ = rate; }
  const Vec3& rate() const { return rate_; }
  bool deforming() const { return !rate_.isZero(); }

  /// The stretch of one step, 1 + rate·dt per axis.
  Vec3 step_factor(double dt) const { return Vec3::Ones() + dt * rate_; }
  /// The work the moving faces do on the contacts in a step of stretch `factor`: -Σ F_j·Δl with
  /// Δl = (factor - 1) ⊙ l the affine change of each branch, from the elastic forces of the last
  /// force evaluation (t_n), whose Σ F_j ⊙ l is `affine_virial` (ForceLoop): no contact is visited.
  static double work(const Vec3& affine_virial, const Vec3& factor) { return -affine_virial.dot(factor - Vec3::Ones()); }
  /// Maps the cell (box.hi) and the points of `position` and of `follower` (the neighbour list's
  /// build positions, which move with the cell) by `factor` about box.lo. Over threads when `parallel`.
  static void apply(const Vec3& factor, shearperm::PeriodicBox& box, std::vector<Vec3>& position, std::vector<Vec3>& follower, bool parallel);

 private:
  Vec3 rate_ = Vec3::Zero();
};

}  // namespace shearperm::dem
