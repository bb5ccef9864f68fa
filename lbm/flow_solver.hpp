#pragma once
// Steady flow on a FluidDomain, driven by a uniform body force (`--bc periodic`) or by fixed
// densities beyond the two open faces (`--bc pressure`, the paper's set-up). The open faces use the
// non-equilibrium extrapolation of Guo, Zheng & Shi (2002, Chin. Phys. 11:366): a ghost node one
// layer outside each face carries f_q = f_q^eq(ρ_set, u_ref) + (f_q - f_q^eq)(ref), ref being the
// face node at the ghost's lateral position; the imposed pressures p = c_s² ρ act at the ghost
// planes, n[axis] + 1 lattice spacings apart. Fused
// streaming and collision in place on one lattice (the AA pattern: even steps touch only the node's
// own populations, odd steps gather from and scatter to the neighbours through one table, with
// half-way bounce-back folded into it), structure of arrays, OpenMP over blocks of nodes, the
// collision vectorized over each block; Guo et al. (2002) forcing split into its symmetric
// and antisymmetric parts for TRT. Deterministic for a thread count (no reductions in the update;
// the convergence check sums in node order).
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "lbm/collision.hpp"
#include "lbm/communicator.hpp"
#include "lbm/fluid_domain.hpp"

namespace shearperm::lbm {

/// Storage of the populations: double, or single (float, half the memory traffic; arithmetic stays
/// double and the stored values are deviations from the rest state).
enum class Precision { single, double_ };

struct FlowSettings {
  Relaxation relaxation = trt(1.0);
  int axis = 0;                              // flow axis (convergence is judged on its velocity)
  std::array<double, 3> force{1e-6, 0, 0};  // body force density, lattice units
  double rho_inlet = 1.0, rho_outlet = 1.0;  // ghost densities on the open faces (domain.open_axis)
  Precision precision = Precision::double_;
  // called at every convergence check with (step, relative change); for progress output
  std::function<void(long, double)> on_check;
  // checkpoints (empty path: none), written at the first convergence check after each interval of
  // wall time (0: at every check); with `resume`, a checkpoint found at the path is continued
  std::string checkpoint_path;
  double checkpoint_interval_s = 60;
  bool resume = false;
  long max_steps = 200000;
  long check_every = 200;
  double tolerance = 1e-9;  // relative change of the mean velocity between checks
  // jump along the slowest mode once the mean velocity converges geometrically
  // (lbm/mode_extrapolation.hpp); keeps each node's ρ and u from the last check (32 B a node)
  bool extrapolate = true;
  // the ranks of a decomposed domain (FluidDomain::peers); null: one rank, the whole image
  Communicator* comm = nullptr;
};

struct FlowField {
  std::vector<double> rho, ux, uy, uz;   // per fluid node
  std::array<double, 3> superficial{};    // Σ u over fluid nodes / all voxels (Eq. 13's superficial velocity)
  long steps = 0;
  long steps_run = 0;        // steps taken by this call (fewer than `steps` after a resume)
  long resumed_from = 0;     // the checkpoint's step, 0 for a fresh start
  bool converged = false;
  long extrapolations = 0;   // jumps along the slowest mode (mode_extrapolation.hpp)
  double relative_change = 0;
  double max_speed = 0;
  // Σ over fluid nodes of 2 ε_ij ε_ij (Eq. 14, lattice units), the strain rate taken locally from the
  // non-equilibrium second moment, ε = -3ω+/(2ρ) Σ_q c c (f_q - f_q^eq) (the O(F u) forcing correction
  // is dropped: it is ~1e-4 of the moment at the velocities used)
  double dissipation = 0;
  std::vector<double> node_dissipation;  // the same 2 ε_ij ε_ij per fluid node (its sum is `dissipation`)
};

/// Largest Mach number tolerated before a run is stopped (compressibility error grows as Ma²).
inline constexpr double kMaxMach = 0.1;

/// Throws std::runtime_error naming the cause and the remedy for a non-finite field, Mach number
/// above kMaxMach, or a density outside [0.5, 2].
void check_stability(double max_speed, double rho_min, double rho_max, long step);

/// Runs to steady state. Throws std::runtime_error on divergence (see check_stability), and
/// shearperm::InputError when the checkpoint to resume was written for another domain or settings.
FlowField solve_flow(const FluidDomain& domain, const FlowSettings& settings);

/// The driving pressure gradient along settings.axis, lattice units: the body force plus, with open
/// faces, c_s² (ρ_in - ρ_out) over the n + 1 spacings between the ghost planes.
double driving_gradient(const FlowSettings& settings, const FluidDomain& domain);

/// Permeability from the dissipation: by the power balance of steady Stokes flow,
/// ν Σ 2ε:ε = G · Σ u, so ν² D / (G² V) equals k; the difference from `permeability_lattice`
/// measures the discretization.
double permeability_from_dissipation(const FlowField& flow, const FlowSettings& settings, const FluidDomain& domain);

/// Permeability in lattice units² along the axis: k = ν ρ0 <u>_superficial / G (Darcy, Eq. 13, ρ0 = 1).
double permeability_lattice(const FlowField& flow, const FlowSettings& settings, const FluidDomain& domain);

}  // namespace shearperm::lbm
