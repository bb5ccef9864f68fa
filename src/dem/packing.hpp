#pragma once
// The first two stages of the paper's shear test (Sect. 2.1.2): grains of a size distribution
// placed sparse and at random in a periodic cell, then compacted isotropically, without friction,
// by shrinking the cell under a stress servo to a target mean stress (Eq. 3).
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <vector>

#include "core/grain_size.hpp"
#include "dem/equilibrium.hpp"
#include "dem/world.hpp"

namespace shearperm::dem {

/// Random sequential placement without overlaps (periodic minimum image) of diameters drawn from
/// `psd` until they fill `solid_fraction` of the cell, largest first. Throws std::invalid_argument
/// for a solid fraction outside (0, 0.3] (random placement jams above ~0.3) or a cell whose
/// periodic lengths are not positive, std::runtime_error when a grain finds no free place in
/// 100000 tries.
Particles sparse_random_packing(const GrainSizeDistribution& psd, const PeriodicBox& cell, double solid_fraction, int material, double density,
                                std::uint64_t seed);

/// The paper's isotropic, frictionless compaction (Sect. 2.1.2), in three phases:
///  gas       the sparse cell shrinks isotropically at `gas_rate` until the solid fraction reaches
///            `quasi_static_from` (or, for a PSD that jams early, the mean stress half the target;
///            collisions in the dense gas set off brief stress peaks well below that);
///  approach  each axis is strained by its own servo, rate_a = gain (σ_aa - σ*)/σ* (shrinking while
///            below the target), capped at `quasi_static_rate`, so that the network forms at an
///            inertial number I = γ̇ d50 √(ρ/σ*) of at most the scene's (1e-3: quasi-static);
///  relax     FIRE (fire_step) takes the kinetic energy out until the assembly is in static
///            equilibrium: the unbalanced force ratio below `max_unbalanced` and the kinetic energy
///            below `max_kinetic_to_elastic` of the elastic energy (Cundall's and YADE's stopping
///            tests), both holding over `hold_steps` of plain dynamics in a fixed cell, with every
///            normal stress within `stress_tolerance` of the target. Two ways to hold σ* meanwhile:
///   enthalpy the cell's three strains are degrees of freedom of the same FIRE descent,
///            which minimizes the enthalpy H = U + σ* V over the grains' positions and the cell
///            (Parrinello & Rahman 1981 with Andersen's 1980 piston; Dagois-Bohy et al. 2012,
///            PRL 109:095703, and Guénolé et al. 2020, Comput. Mater. Sci. 175:109584, for FIRE at
///            fixed pressure): at its minimum the forces balance and σ_aa = σ* on each axis;
///   restrain (default) the grains relax in the fixed cell; a relaxed state whose stresses have drifted out
///            of the tolerance (the network rearranges: near jamming a frictionless packing creeps)
///            is strained back by the servo and relaxed again ("restrains"); each axis is strained
///            to within half the tolerance of σ* (1 + c), c the relative change of its stress over
///            the last relaxation (|c| <= 5%), so that the next relaxation's drop lands it at the
///            target.
struct CompactionSettings {
  enum class Relax { enthalpy, restrain };
  /// "enthalpy" or "restrain", as the scene key spells it.
  static const char* name(Relax r) { return r == Relax::enthalpy ? "enthalpy" : "restrain"; }
  double target_mean_stress = 416e3;  // σ*, Pa (the paper's)
  double gas_rate = 200;              // 1/s, shrinking rate of the gas phase
  double quasi_static_from = 0.60;    // solid fraction that ends the gas phase (below jamming, ~0.64)
  double quasi_static_rate = 12.5;    // 1/s, cap of each axis' rate from then on (I = 1e-3 for the paper's sand)
  double gain = 20;                   // 1/s per unit relative stress error (higher stirs the packing while it relaxes)
  double max_unbalanced = 1e-3;
  double max_kinetic_to_elastic = 1e-6;
  double stress_tolerance = 0.01;
  long hold_steps = 1000;
  double fire_max_step = 1.5;  // FIRE's largest step over the critical (Rayleigh) step
  Relax relax = Relax::restrain;
  // of `restrain` only:
  double relax_gain = 0;       // 1/s: a servo of this gain follows the stresses while FIRE relaxes (0: fixed cell)
  double early_restrain = 1;   // restrain when within this factor of the stillness limits (1: only at a minimum)
  double drift_limit = 0.1;    // a relaxation whose stresses drift this far (relative) is strained back at once
  double aim_fraction = 1;     // a restrain aims past σ* by this fraction of the last relaxation's change
  long max_steps = 3000000;
  long measure_every = 10;  // steps between stress evaluations (the rates are held between)
  struct Progress {
    long step = 0;
    const char* phase = "";
    double solid_fraction = 0, mean_stress = 0, unbalanced = 0, kinetic_to_elastic = 0;
  };
  std::function<void(const Progress&)> progress;  // called at each evaluation, if set
};

struct CompactionResult {
  bool reached = false;   // equilibrium at the target within max_steps
  long steps = 0;
  long gas_steps = 0, approach_steps = 0, relax_steps = 0;
  long restrains = 0;     // relaxed states strained back to the target stress
  double mean_stress = 0;      // Pa
  Eigen::Matrix3d stress;      // Pa, Eq. 3, compression positive
  double solid_fraction = 0;   // Σ grain volumes / cell volume
  double unbalanced = 0;       // unbalanced force ratio at the end
  double kinetic_to_elastic = 0;
  double largest_stress_deviation = 0;  // max_a |σ_aa/σ* - 1|
  ContactNetwork network;      // coordination, mechanical coordination, rattlers
};

/// Mean stress of Eq. 3 over the World's grain contacts (compression positive), Pa.
Eigen::Matrix3d world_stress(const World& w);
Eigen::Matrix3d world_stress(const World& w, const std::vector<World::Contact>& contacts);  // of these contacts of w

/// Unbalanced force ratio, kinetic / elastic energy and the contact network of a World now (the
/// free grains' resultants; rigid bodies' members and fixed grains are left out).
double unbalanced_force_ratio(const World& w);
double unbalanced_force_ratio(const World& w, const std::vector<World::Contact>& contacts);
ContactNetwork contact_network(const World& w);

/// FIRE's state between steps (Bitzek et al. 2006, PRL 97:170201, with their parameters N_min = 5,
/// f_inc = 1.1, f_dec = 0.5, α_start = 0.1, f_α = 0.99; the time step grows to at most
/// `max_dt_factor` times the World's own, which fire_step needs in `nominal_dt`).
struct FireState {
  double nominal_dt = 0;
  double max_dt_factor = 5;
  double alpha = 0.1;
  long downhill_steps = 0;
};
/// The periodic cell as three more degrees of freedom of a FIRE descent of the enthalpy: each axis'
/// strain rate ε̇_a (1/s) is driven by its generalized force f_a = -∂H/∂ε_a = virial_a - σ* V (J;
/// World::elastic_virial) through a piston mass M_a (kg m²), M_a ε̈_a = f_a.
struct CellDof {
  Vec3 rate = Vec3::Zero();
  Vec3 force = Vec3::Zero();
  Vec3 mass = Vec3::Ones();
};
/// Andersen's (1980) choice of piston mass: the cell's own period along each axis, 2π √(M_a / K_a),
/// is the time sound takes to cross it, L_a / c with c² = K_a / (grains' mass); so M_a = m L_a² / (2π)²,
/// whatever the packing's stiffness K_a.
Vec3 andersen_piston_mass(const World& w);
/// f_a = virial_a - σ* V of the World's last force evaluation (J).
Vec3 cell_force(const World& w, double target_stress);

/// One FIRE update of the free grains' velocities after a step: with P = Σ F·v > 0 the velocity
/// (a 3N vector) is turned towards the force, v ← (1 - α) v + α |v| F/|F|, and after 5 steps
/// downhill the step grows by 1.1 and α shrinks by 0.99; with P <= 0 every velocity is set to zero,
/// the step halves (not below the nominal one) and α restarts. The kinetic energy this removes is
/// booked as numerical dissipation, so that the energy balance still closes. With `cell`, P adds
/// f·ε̇ (W, as F·v) and the cell's rates are turned (in their own 3-space) and stopped likewise;
/// the caller sets `cell->force` for the World's state first.
void fire_step(World& w, FireState& state, CellDof* cell = nullptr);

/// Runs the three phases above on a World whose box is periodic along x, y and z. The caller sets
/// the friction (the paper compacts frictionless, then restores it). Throws std::invalid_argument
/// for a box not periodic in all axes or non-positive rates, stresses or tolerances.
CompactionResult compact_isotropic(World& w, const CompactionSettings& s);

/// compact_isotropic one step at a time, so that a caller can checkpoint it between steps:
///   IsotropicCompaction c(w, s); while (!c.finished()) c.advance(); result = c.finish();
/// is compact_isotropic. save() writes the loop's own state (phase, servo and its aim, FIRE's and
/// the cell's state, the hold and phase counters); the World is saved beside it (World::save), and
/// load() into a compaction built on a World of the same scene, with World::load, continues bit
/// for bit.
class IsotropicCompaction {
public:
  /// Throws std::invalid_argument as compact_isotropic does.
  IsotropicCompaction(World& w, const CompactionSettings& s);
  bool finished() const { return done_ || out_.steps >= s_.max_steps; }
  /// One pass of the loop: the servo's evaluation when due (every measure_every steps), then one step.
  void advance();
  long steps() const { return out_.steps; }
  /// The measures at the end; the World's strain rate and time step are restored.
  CompactionResult finish();
  void save(std::ostream& os) const;
  /// Throws std::runtime_error for a truncated or damaged stream.
  void load(std::istream& is);

private:
  enum class Phase : std::uint8_t { gas, approach, relax };
  void evaluate();
  void step();

  World& w_;
  CompactionSettings s_;
  CompactionResult out_;
  Phase phase_ = Phase::gas;
  bool servo_ = true, done_ = false, enthalpy_ = false;
  Vec3 aim_ = Vec3::Zero(), relax_start_ = Vec3::Zero();
  long every_ = 1, held_ = 0;  // held_: steps the equilibrium tests have held
  double nominal_dt_ = 0;
  FireState fresh_, fire_;
  CellDof cell_;                         // enthalpy: the cell's strain rates, forces and piston masses
  std::vector<World::Contact> contacts_;  // refilled at each evaluation (its capacity kept: no page faults)
};

}  // namespace shearperm::dem
