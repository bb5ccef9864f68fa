#pragma once
// Scenes of the simple shear test (`shearperm shear`, TOML, SI units). Keys:
//   [material]   name, young | shear_modulus, poisson, density, friction, restitution | damping
//                (the grains; compaction runs with friction 0, the shear with this friction)
//   [packing]    d50, d10 (by volume; a log-normal), or gradation = [[d, percent passing by volume],
//                ...] (a sieve curve, log-linear between points), size = [x, y, z] of the compacted assembly (y the height),
//                sparse_solid_fraction (0.25), expected_solid_fraction (0.65: sizes the sparse cell), seed
//   [compaction] mean_stress (416e3), gas_rate (200 1/s), quasi_static_from (0.60), inertial_number (1e-3),
//                gain (20 1/s), max_unbalanced (1e-3), max_kinetic_to_elastic (1e-6), stress_tolerance (0.01),
//                hold_steps (1000), relax (enthalpy | restrain), max_steps (CompactionSettings, packing.hpp)
//   [shear]      vertical_stress (= mean_stress), inertial_number (1e-3), strain (0.2), platen_thickness
//                (2 d50), snapshot_every (0.02), ramp_strain (0.002), servo (impedance | step_fraction),
//                servo_impedance_factor (1), servo_integral_round_trips (0.5), servo_gain (0.2, step_fraction),
//                settle_hold (500), settle_tolerance (0.02)
//   [run]        dt, safety (0.3), tangential, mass_damping, skin, damping_components, damping_mass,
//                history_every (steps; 0: every 0.1% strain), checkpoint_every (steps; 0: every 1% strain),
//                compaction_checkpoint_every (steps; 0: kCompactionCheckpointEvery), profile_every (steps
//                between RUN/profile_history.csv records; 0: none), profile_slabs (0: one per 2 d50)
// The shear rate follows from the inertial number I = γ̇ d50 √(ρ/σ_yy) (GDR MiDi 2004; I <= 1e-3
// is quasi-static).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/grain_size.hpp"
#include "dem/packing.hpp"
#include "dem/simple_shear.hpp"

namespace shearperm::dem {

struct ShearScene {
  Material material;
  GrainSizeDistribution psd;  // the D10/D50 log-normal or a sieve curve
  Vec3 size = Vec3::Zero();  // m
  double sparse_solid_fraction = 0.25, expected_solid_fraction = 0.65;
  std::uint64_t seed = 1;
  CompactionSettings compaction;
  ShearSettings shear;  // shear_rate from the inertial number
  double inertial_number = 1e-3;             // of the shear
  double compaction_inertial_number = 1e-3;  // of the compaction's approach, at the target stress
  double final_strain = 0.2, snapshot_every = 0.02;
  long settle_hold = 500;
  double settle_tolerance = 0.02;
  Settings settings;
  long history_every = 0, checkpoint_every = 0;  // steps (0: by strain, see above)
  long compaction_checkpoint_every = 0;          // steps between the compaction's checkpoints (0: kCompactionCheckpointEvery)
  long profile_every = 0;                        // steps between RUN/profile_history.csv records (0: none)
  int profile_slabs = 0;                         // slabs of a profile (0: one per 2 d50 of the free height)
  std::string source;

  /// The sparse cell: `size` scaled so that the grains at expected_solid_fraction fill it.
  PeriodicBox sparse_cell() const;
};

/// Throws shearperm::InputError "FILE:LINE: problem; hint" for a TOML error, an unknown section or
/// key, a missing key, an impossible PSD (d10 >= d50 or <= 0; a gradation curve not increasing, not
/// from 0 to 100%, with a size <= 0, or given beside d50/d10), a stress <= 0, a non-positive size,
/// inertial number, strain or snapshot interval, a platen thickness over a quarter of the height,
/// and a malformed --set override.
ShearScene load_shear_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides);

/// The compaction's checkpoint interval when the scene gives none: on the default scene (~15,000
/// grains, two threads) 10,000 steps take ~12 s and a checkpoint well under 1% of that.
inline constexpr long kCompactionCheckpointEvery = 10000;

/// The scene as the shear run sees it (overrides applied, [campaign] left out), as canonical TOML
/// text: the shear's fingerprint (summary.json's scene_fingerprint; the campaign's shear stage).
std::string shear_scene_text(const std::filesystem::path& scene, const std::vector<std::string>& overrides);

}  // namespace shearperm::dem
