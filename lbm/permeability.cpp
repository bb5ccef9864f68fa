#include "lbm/permeability.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "lbm/d3q19.hpp"
#include "lbm/exact_sum.hpp"
#include "lbm/percolation.hpp"
#include "lbm/slab_percolation.hpp"

namespace shearperm::lbm {
namespace {

/// `whole`: the whole image's dimensions (a rank's request holds only its slab).
void validate(const PermeabilityRequest& r, const std::array<std::int64_t, 3>& whole) {
  const std::int64_t voxels = r.n[0] * r.n[1] * r.n[2];
  if (voxels <= 0 || static_cast<std::int64_t>(r.solid.size()) != voxels) throw std::invalid_argument("the image is empty");
  if (r.axis < 0 || r.axis > 2) throw std::invalid_argument("--axis must be x, y or z");
  if (!(r.tau > 0.5)) throw std::invalid_argument("--tau must exceed 0.5 (viscosity (tau - 1/2)/3 must be positive)");
  if (!(r.gradient > 0)) throw std::invalid_argument("--gradient must be positive");
  if (r.mirror && r.boundary == Boundary::pressure) throw std::invalid_argument("--mirror needs --bc periodic");
  if (r.boundary == Boundary::pressure && whole[r.axis] < 2) throw std::invalid_argument("--bc pressure needs at least 2 voxels along --axis");
  if (r.max_steps <= 0 || r.check_every <= 0) throw std::invalid_argument("--max-steps must be positive");
  if (!(r.tolerance > 0)) throw std::invalid_argument("--tol must be positive");
}

/// Which axes wrap: the flow axis with a body force only; the lateral ones as asked (by default none
/// between pressure faces, all with a body force).
std::array<bool, 3> wrapping_axes(const PermeabilityRequest& r) {
  const bool pressure = r.boundary == Boundary::pressure;
  std::array<bool, 3> periodic{!pressure, !pressure, !pressure};
  if (r.lateral_periodic) {
    periodic[(r.axis + 1) % 3] = (*r.lateral_periodic)[0];
    periodic[(r.axis + 2) % 3] = (*r.lateral_periodic)[1];
  }
  return periodic;
}

Relaxation relaxation_for(const PermeabilityRequest& r) {
  return r.collision == Collision::bgk ? bgk(r.tau) : trt(r.tau, r.magic);
}

/// The pore voxels of the whole image (all ranks').
double pore_count(const std::vector<std::uint8_t>& solid, Communicator& comm) {
  double pores = static_cast<double>(std::count(solid.begin(), solid.end(), std::uint8_t{0}));
  comm.sum(std::span<double>(&pores, 1));
  return pores;
}

/// |Q_first - Q_last| / mean of the mass fluxes Σ ρu through the first and last layers normal to the
/// axis (ρu, not u: with a pressure drop the density varies by Δρ along the axis).
double face_flux_mismatch(const FluidDomain& d, const FlowField& flow, int axis, Communicator& comm) {
  const std::vector<double>& u = axis == 0 ? flow.ux : axis == 1 ? flow.uy : flow.uz;
  ExactSum flux[2];  // first, last layer
  for (std::size_t node = 0; node < d.updated; ++node) {
    const std::array<std::int64_t, 3> x = d.global_position(node);
    if (x[axis] == 0) flux[0].add(flow.rho[node] * u[node]);
    if (x[axis] == d.whole[axis] - 1) flux[1].add(flow.rho[node] * u[node]);
  }
  sum_over_ranks(flux, comm);
  const double first = flux[0].value(), last = flux[1].value();
  const double mean = 0.5 * (first + last);
  return mean != 0 ? std::abs(first - last) / std::abs(mean) : 0.0;
}

}  // namespace

std::vector<std::uint8_t> mirror_along(const std::array<std::int64_t, 3>& n, const std::vector<std::uint8_t>& solid, int axis) {
  std::array<std::int64_t, 3> m = n;
  m[axis] *= 2;
  std::vector<std::uint8_t> out(static_cast<std::size_t>(m[0] * m[1] * m[2]));
  for (std::int64_t k = 0; k < m[2]; ++k)
    for (std::int64_t j = 0; j < m[1]; ++j)
      for (std::int64_t i = 0; i < m[0]; ++i) {
        std::int64_t x[3] = {i, j, k};
        if (x[axis] >= n[axis]) x[axis] = 2 * n[axis] - 1 - x[axis];
        out[static_cast<std::size_t>(i + m[0] * (j + m[1] * k))] = solid[static_cast<std::size_t>(x[0] + n[0] * (x[1] + n[1] * x[2]))];
      }
  return out;
}

std::uint64_t permeability_memory_bytes(const PermeabilityRequest& r) {
  const auto pores = static_cast<std::uint64_t>(std::count(r.solid.begin(), r.solid.end(), std::uint8_t{0}));
  const std::uint64_t copies = r.mirror ? 2 : 1;  // the mirrored domain is twice the image
  const std::uint64_t voxels = copies * r.solid.size(), fluid = copies * pores;
  const std::uint64_t population = r.precision == Precision::single ? sizeof(float) : sizeof(double);
  const std::uint64_t masks = 4 * voxels;  // the image read, the request's copy, the percolating and the simulated masks
  const std::uint64_t building = masks + 8 * voxels + fluid * (8 + kQ * 4);
  const std::uint64_t extrapolation = r.extrapolate ? 4 * 8 : 0;  // ρ and u of the last check
  const std::uint64_t solving = masks + fluid * (kQ * population + 2 * kQ * 4 + 8 + 5 * 8 + extrapolation);  // one lattice (in-place streaming)
  return std::max(building, solving);
}

PermeabilityResult compute_permeability(const PermeabilityRequest& r) {
  SerialCommunicator serial;
  return compute_permeability(r, Slab::whole_image(r.n, r.axis >= 0 && r.axis < 3 ? r.axis : 0), serial);
}

nlohmann::json to_json(const PermeabilityResult& res) {
  return {{"k", res.k},
          {"k_darcy", res.k / kDarcy},
          {"k_dissipation", res.k_dissipation},
          {"dissipation", res.k_dissipation},
          {"percolating", res.percolating},
          {"converged", res.converged},
          {"steps", res.steps},
          {"resumed_from", res.flow.resumed_from},
          {"extrapolations", res.flow.extrapolations},
          {"relative_change", res.relative_change},
          {"porosity", res.porosity},
          {"percolating_porosity", res.percolating_porosity},
          {"max_mach", res.max_mach},
          {"reynolds", res.reynolds},
          {"flux_mismatch", res.flux_mismatch},
          {"length", res.length},
          {"area", res.area},
          {"fluid_nodes", res.fluid_nodes},
          {"halo_bytes_per_step", res.halo_bytes_per_step},
          {"mflups", res.mflups},
          {"wall_s", res.wall_s}};
}

std::vector<double> speed_on_plane(const PermeabilityResult& p, int normal, std::int64_t index) {
  if (normal < 0 || normal > 2 || index < 0 || index >= p.n[normal]) throw std::invalid_argument("speed_on_plane: no such plane of the image");
  const int u = normal == 0 ? 1 : 0, v = normal == 2 ? 1 : 2;  // the plane's axes, u fastest
  std::vector<double> plane(static_cast<std::size_t>(p.n[u] * p.n[v]), 0.0);
  const std::array<std::int64_t, 3>& g = p.node_grid;
  for (std::size_t node = 0; node < std::min(p.owned_nodes, p.voxel_of_node.size()); ++node) {
    const std::int64_t w = p.voxel_of_node[node];
    std::array<std::int64_t, 3> x{w % g[0], (w / g[0]) % g[1], w / (g[0] * g[1])};
    if (p.split_axis >= 0) x[p.split_axis] += p.first_layer;
    if (x[normal] != index) continue;
    const double speed = std::sqrt(p.flow.ux[node] * p.flow.ux[node] + p.flow.uy[node] * p.flow.uy[node] + p.flow.uz[node] * p.flow.uz[node]);
    plane[static_cast<std::size_t>(x[u] + p.n[u] * x[v])] = speed * p.velocity_scale;
  }
  return plane;
}

PermeabilityResult compute_permeability_over_ranks(const PermeabilityRequest& whole, Communicator& comm) {
  if (!comm.distributed()) return compute_permeability(whole);
  validate(whole, whole.n);
  const Slab slab = balanced_slab(whole.n, whole.solid, whole.axis, comm.rank(), comm.size());
  PermeabilityRequest part = whole;
  part.n = slab.owned_dimensions();
  part.solid = slab_layers(slab, whole.solid);
  return compute_permeability(part, slab, comm);
}

PermeabilityResult compute_permeability(const PermeabilityRequest& r, const Slab& slab, Communicator& comm) {
  const auto start = std::chrono::steady_clock::now();
  validate(r, slab.whole);
  if (comm.distributed() && (r.mirror || slab.axis != r.axis))
    throw std::invalid_argument("a run over several ranks splits the image along the flow axis and cannot --mirror");
  if (r.n != slab.owned_dimensions()) throw std::invalid_argument("the image part differs from its slab's layers");
  PermeabilityResult out;
  const double voxels = static_cast<double>(slab.whole[0] * slab.whole[1] * slab.whole[2]);
  const double pores_given = pore_count(r.solid, comm);
  if (pores_given == 0) throw std::invalid_argument("the image is all solid: there is no pore space to flow through");
  out.porosity = pores_given / voxels;
  const int a1 = (r.axis + 1) % 3, a2 = (r.axis + 2) % 3;
  out.area = static_cast<double>(slab.whole[a1] * slab.whole[a2]) * r.dx * r.dx;

  // phase 1: only the pore space connected from inlet to outlet carries flow
  const bool pressure = r.boundary == Boundary::pressure;
  const std::array<bool, 3> periodic = wrapping_axes(r);
  const PercolatingPores pores = keep_percolating_pores(slab, r.solid, periodic, comm);
  out.percolating_porosity = static_cast<double>(pores.kept) / voxels;
  out.percolating = pores.percolating();
  out.n = slab.whole;
  if (!out.percolating) {
    out.converged = true;  // k = 0 is exact: no path from inlet to outlet
    out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
  }

  // phase 2: the simulated domain: open faces along the axis, or fully periodic (optionally mirrored)
  std::vector<std::uint8_t> mask = pores.solid;
  Slab simulated = slab;
  simulated.wraps = !pressure;
  if (r.mirror) {
    mask = mirror_along(r.n, mask, r.axis);
    out.n[r.axis] *= 2;
    simulated.whole = out.n, simulated.last = out.n[r.axis];
  }
  mask = with_halo_layers(simulated, std::move(mask), comm);
  const FluidDomain domain = build_slab_domain(simulated, mask, periodic, pressure ? r.axis : -1);
  double counts[2] = {static_cast<double>(domain.updated), 0};  // fluid nodes, halo populations traded per two steps
  for (const HaloPeer& p : domain.peers) counts[1] += static_cast<double>(p.owned_slots.size() + p.halo_slots.size());
  comm.sum(counts);
  const double fluid_nodes = counts[0];
  out.halo_bytes_per_step = 0.5 * counts[1] * (r.precision == Precision::single ? sizeof(float) : sizeof(double));
  // the drive acts between the ghost planes (pressure) or over the period
  out.length = static_cast<double>(out.n[r.axis] + (pressure ? 1 : 0)) * r.dx;

  // phase 3: solve
  FlowSettings s;
  s.relaxation = relaxation_for(r);
  s.axis = r.axis;
  s.precision = r.precision;
  s.force = {0, 0, 0};
  if (pressure) {
    const double drop = r.gradient * static_cast<double>(out.n[r.axis] + 1) / kCs2;  // density drop
    s.rho_inlet = 1.0 + 0.5 * drop;
    s.rho_outlet = 1.0 - 0.5 * drop;
  } else {
    s.force[r.axis] = r.gradient;
  }
  s.max_steps = r.max_steps;
  s.check_every = r.check_every;
  s.tolerance = r.tolerance;
  s.extrapolate = r.extrapolate;
  s.on_check = r.on_check;
  s.checkpoint_path = r.checkpoint;
  s.checkpoint_interval_s = r.checkpoint_interval_s;
  s.resume = r.resume;
  if (comm.distributed()) s.comm = &comm;
  const auto t_solve = std::chrono::steady_clock::now();
  out.flow = solve_flow(domain, s);
  const double solve_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_solve).count();

  // phase 4: evaluate (Eq. 13 with the superficial velocity over the whole image; Eq. 14)
  out.converged = out.flow.converged;
  out.steps = out.flow.steps;
  out.relative_change = out.flow.relative_change;
  out.k_lattice = permeability_lattice(out.flow, s, domain);
  out.k = out.k_lattice * r.dx * r.dx;
  out.k_dissipation = permeability_from_dissipation(out.flow, s, domain) * r.dx * r.dx;
  out.max_mach = out.flow.max_speed / std::sqrt(kCs2);
  const double interstitial = out.flow.superficial[r.axis] * static_cast<double>(domain.voxels()) / fluid_nodes;
  out.reynolds = interstitial * std::sqrt(std::max(out.k_lattice, 0.0)) / s.relaxation.viscosity();
  out.flux_mismatch = face_flux_mismatch(domain, out.flow, r.axis, comm);
  out.fluid_nodes = static_cast<std::int64_t>(fluid_nodes);
  out.mflups = fluid_nodes * static_cast<double>(out.flow.steps_run) / solve_s / 1e6;
  out.voxel_of_node = domain.voxel_of_node;
  out.node_grid = domain.n, out.split_axis = domain.split_axis, out.first_layer = domain.first_layer, out.owned_nodes = domain.updated;
  out.velocity_scale = s.relaxation.viscosity() * r.dx * r.dx / driving_gradient(s, domain);
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace shearperm::lbm
