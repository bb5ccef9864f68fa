#pragma once
// Permeability of a binary image along one axis (paper Eq. 13), its validity, and the dissipation
// estimate (Eq. 14). compute_permeability() runs as its named phases: validate the request, keep the
// percolating pores, make the domain (mirrored if asked), solve, evaluate.
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lbm/communicator.hpp"
#include "lbm/flow_solver.hpp"
#include "lbm/slab_domain.hpp"

namespace shearperm::lbm {

enum class Collision { bgk, trt };
enum class Boundary { pressure, periodic };

struct PermeabilityRequest {
  std::array<std::int64_t, 3> n{0, 0, 0};
  std::vector<std::uint8_t> solid;  // non-zero = solid, x fastest
  double dx = 1;                    // voxel edge [m]
  int axis = 0;
  Collision collision = Collision::trt;
  double tau = 1.0;
  double magic = 3.0 / 16.0;        // TRT Λ
  // pressure: fixed densities beyond the two faces normal to the axis, no-slip on the four others
  // (the paper's set-up); periodic: fully periodic, driven by a body force
  Boundary boundary = Boundary::pressure;
  bool mirror = false;              // periodic only: append the image reflected along the axis
  // the axes other than the flow axis that wrap (the rest are no-slip walls); unset: none with
  // `pressure`, all with `periodic` (a sheared specimen: its periodic x and z wrap, its platens are walls)
  std::optional<std::array<bool, 2>> lateral_periodic;
  Precision precision = Precision::double_;  // storage of the populations
  double gradient = 1e-5;           // driving pressure gradient (= body force density), lattice units
  long max_steps = 100000;
  long check_every = 100;
  double tolerance = 1e-6;          // relative change of k between checks
  bool extrapolate = true;          // jumps along the slowest mode (FlowSettings::extrapolate)
  std::function<void(long, double)> on_check;  // progress: (step, relative change) at each check
  std::string checkpoint;               // checkpoint file ("" none), see FlowSettings
  double checkpoint_interval_s = 60;
  bool resume = false;
};

struct PermeabilityResult {
  bool percolating = false;
  bool converged = false;
  double k = 0;                  // [m²]
  double k_lattice = 0;          // [voxels²]
  double k_dissipation = 0;      // [m²], the same k from Eq. 14 through the power balance
  double porosity = 0;           // of the image as given
  double percolating_porosity = 0;
  long steps = 0;
  double relative_change = 0;
  double max_mach = 0;
  double reynolds = 0;           // interstitial velocity · √k / ν
  double flux_mismatch = 0;      // |Q_inlet - Q_outlet| / mean mass flux, first and last layers
  double length = 0;             // [m] along the axis, over which the drive acts
  double area = 0;               // [m²] normal to the axis, for the superficial velocity
  std::int64_t fluid_nodes = 0;
  double mflups = 0;
  double halo_bytes_per_step = 0;  // sent by all ranks together per step (0 on one rank)
  double wall_s = 0;
  std::array<std::int64_t, 3> n{0, 0, 0};  // domain simulated (mirrored: twice the axis length)
  std::vector<std::int64_t> voxel_of_node; // for the velocity field output
  // where the nodes lie: voxel_of_node indexes a grid of `node_grid` voxels (a rank's layers with
  // its halo layers), whose layer 0 along `split_axis` (-1: the whole image) is the image's
  // `first_layer`; the first `owned_nodes` nodes are the rank's own, the rest halo copies
  std::array<std::int64_t, 3> node_grid{0, 0, 0};
  int split_axis = -1;
  std::int64_t first_layer = 0;
  std::size_t owned_nodes = 0;
  double velocity_scale = 0;     // lattice velocity -> velocity per unit (∇p/μ) [m²]: ν dx² / G
  FlowField flow;
};

/// Throws std::invalid_argument (naming the option to change) for: an empty image or a size
/// mismatch, an all-solid image, axis outside 0..2, tau <= 0.5, gradient <= 0, max_steps <= 0,
/// tolerance <= 0, mirror with the pressure boundary, an axis of fewer than 2 voxels (pressure); std::runtime_error when the run diverges. A non-percolating image returns
/// k = 0 with percolating = false, without running.
PermeabilityResult compute_permeability(const PermeabilityRequest& request);

/// The same over the ranks of `comm`, each holding the layers of `slab` (request.n is
/// slab.owned_dimensions(), request.solid those layers; the slab axis is the flow axis); collective.
/// Every rank returns the whole image's numbers, which equal the one-rank run's but for the order
/// of the global sums; voxel_of_node (local voxel indices) and the flow fields are the rank's nodes,
/// its own first and then its halo copies; the node dissipations its own nodes only. Throws as above, and std::invalid_argument for --mirror over several ranks or a slab that
/// disagrees with the request.
PermeabilityResult compute_permeability(const PermeabilityRequest& request, const Slab& slab, Communicator& comm);

/// `whole` solved over the ranks of `comm` when every rank holds the whole image (a campaign's
/// block or specimen): each rank keeps its balanced_slab along the flow axis; collective. Every rank
/// returns the one-rank run's numbers (the global sums are order-free: exact_sum.hpp). Throws as
/// above, and std::invalid_argument when there are fewer layers than ranks or a slab has no pore.
PermeabilityResult compute_permeability_over_ranks(const PermeabilityRequest& whole, Communicator& comm);

/// The checkpoint file of this rank: `path` itself on one rank, `path.rankIofR` over several (each
/// rank saves its own slab's state).
inline std::string checkpoint_of_rank(const std::string& path, const Communicator& comm) {
  return comm.distributed() ? path + ".rank" + std::to_string(comm.rank()) + "of" + std::to_string(comm.size()) : path;
}

/// The result's numbers as `shearperm perm` prints them (k, k_darcy, k_dissipation, percolating,
/// converged, steps, resumed_from, extrapolations, relative_change, porosity, percolating_porosity,
/// max_mach, reynolds, flux_mismatch, length, area, fluid_nodes, halo_bytes_per_step, mflups,
/// wall_s; docs/cli.md), without the request's options.
nlohmann::json to_json(const PermeabilityResult& result);

/// The speed |u| (velocity per unit ∇p/μ, m²: lattice speed × velocity_scale) at the voxels of the
/// plane normal to `normal` through layer `index` of the simulated image (its two axes in
/// increasing order, the lower one fastest), 0 in the solid and where another rank owns
/// the voxel: the ranks' planes summed give the whole plane exactly. Throws std::invalid_argument
/// for an axis outside 0..2 or an index outside the image.
std::vector<double> speed_on_plane(const PermeabilityResult& result, int normal, std::int64_t index);

/// Peak memory compute_permeability will take for `request` (bytes), counted from the image before
/// anything large is allocated: per voxel of the simulated domain, the image its caller read, the
/// request's copy, the percolating mask and the simulated mask (1 byte each) and, while the lattice is built, the voxel ->
/// node map (8); per pore voxel (every one, an upper bound on the percolating ones), one lattice of
/// 19 populations (sizeof float or double each), the upstream and odd-step tables (19 × 4 bytes each), the
/// node -> voxel map (8), the five result fields (5 × 8) and, when extrapolating, the last check's
/// ρ and u (4 × 8). Throws nothing.
std::uint64_t permeability_memory_bytes(const PermeabilityRequest& request);

/// Darcy (1 darcy = 9.869233e-13 m²).
inline constexpr double kDarcy = 9.869233e-13;

/// The image reflected along `axis` appended to itself (length 2·n[axis]), which makes a
/// non-periodic image periodic along the flow.
std::vector<std::uint8_t> mirror_along(const std::array<std::int64_t, 3>& n, const std::vector<std::uint8_t>& solid, int axis);

}  // namespace shearperm::lbm
