#pragma once
// The first two stages of the paper's shear test (Sect. 2.1.2): grains of a size distribution
// placed sparse and at random in a periodic cell, then compacted isotropically, without friction,
// by shrinking the cell under a stress servo to a target mean stress (Eq. 3).
#include <cstdint>
#include <functional>

#include "core/grain_size.hpp"
#include "dem/world.hpp"

namespace shearperm::dem {

/// Random sequential placement without overlaps (periodic minimum image) of diameters drawn from
/// `psd` until they fill `solid_fraction` of the cell, largest first. Throws std::invalid_argument
/// for a solid fraction outside (0, 0.3] (random placement jams above ~0.3) or a cell whose
/// periodic lengths are not positive, std::runtime_error when a grain finds no free place in
/// 100000 tries.
Particles sparse_random_packing(const LogNormalPsd& psd, const PeriodicBox& cell, double solid_fraction, int material, double density,
                                std::uint64_t seed);

struct CompactionSettings {
  double target_mean_stress = 416e3;  // Pa (the paper's)
  double tolerance = 0.02;            // |σ_mean - target| / target to count as held
  long hold_steps = 2000;             // consecutive steps within the tolerance to stop
  double max_rate = 200;              // 1/s, ceiling of the cell's strain rate
  long max_steps = 2000000;
  long measure_every = 10;            // steps between stress evaluations (the rate is held between)
  std::function<void(long step, double mean_stress)> progress;  // called at each evaluation, if set
};

struct CompactionResult {
  bool reached = false;
  long steps = 0;
  double mean_stress = 0;      // Pa
  Eigen::Matrix3d stress;      // Pa, Eq. 3, compression positive
  double solid_fraction = 0;   // Σ grain volumes / cell volume
  double coordination = 0;     // 2 × contacts / grains
};

/// Mean stress of Eq. 3 over the World's grain contacts (compression positive), Pa.
Eigen::Matrix3d world_stress(const World& w);

/// Shrinks (or relaxes) the periodic cell isotropically at a rate proportional to the stress error
/// until the mean stress has stayed within the tolerance for hold_steps steps. The caller sets the
/// friction (the paper compacts frictionless, then restores it).
CompactionResult compact_isotropic(World& w, const CompactionSettings& s);

}  // namespace shearperm::dem
