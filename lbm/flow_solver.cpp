#include "lbm/flow_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "core/error.hpp"
#include "core/hash.hpp"
#include "lbm/checkpoint.hpp"
#include "lbm/d3q19.hpp"
#include "lbm/exact_sum.hpp"
#include "lbm/huge_buffer.hpp"
#include "lbm/mode_extrapolation.hpp"

namespace shearperm::lbm {
namespace {

constexpr std::size_t kBlock = 128;  // nodes per block of the update

/// The neighbour table of the odd steps of the AA pattern (see solve_flow_stored_as): for each
/// (q, node), the slot population q is read from, which is slot opposite(q) of the upstream node, or
/// the node's own slot q where the upstream voxel is wall (half-way bounce-back), or the ghost slot
/// of an open link. The same step writes its post-collision population q to table[opposite(q)][node]
/// (the slot the downstream node will read), so one table serves both the gather and the scatter.
HugeBuffer<std::uint32_t> odd_step_table(const FluidDomain& d) {
  const std::size_t N = d.nodes();
  if (kQ * N + d.open_links.size() > std::size_t{UINT32_MAX}) throw std::runtime_error("too many fluid nodes for 32-bit population indices");
  HugeBuffer<std::uint32_t> table(kQ * N);
  for (int q = 0; q < kQ; ++q)
    for (std::size_t n = 0; n < N; ++n) {
      const std::int32_t up = d.upstream[q * N + n];
      table[q * N + n] = static_cast<std::uint32_t>(up >= 0 ? static_cast<std::size_t>(opposite(q)) * N + static_cast<std::size_t>(up) : q * N + n);
    }
  // open links read from the ghost slots stored after the kQ·N populations
  for (std::size_t g = 0; g < d.open_links.size(); ++g) {
    const OpenLink& l = d.open_links[g];
    table[l.q * N + static_cast<std::size_t>(l.node)] = static_cast<std::uint32_t>(kQ * N + g);
  }
  return table;
}

/// The slot that holds the post-collision population q of `node` once `steps_done` steps have run:
/// even steps (and the initial state) leave it in the node's own slot opposite(q), odd steps in the
/// slot the downstream node reads.
inline std::size_t post_collision_slot(const HugeBuffer<std::uint32_t>& table, std::size_t N, long steps_done, int q, std::size_t node) {
  const std::size_t own = static_cast<std::size_t>(opposite(q)) * N + node;
  return steps_done % 2 == 0 ? own : table[own];
}

/// The slot that the step after `steps_done` reads population q of `node` from (its pre-collision
/// value: streamed, bounced back or from the ghost).
inline std::size_t pre_collision_slot(const HugeBuffer<std::uint32_t>& table, std::size_t N, long steps_done, int q, std::size_t node) {
  return steps_done % 2 == 0 ? table[q * N + node] : q * N + node;
}

/// The paper's Eq. 10 (second-order equilibrium, c_s² = 1/3).
double equilibrium(int q, double rho, double u0, double u1, double u2) {
  const double cu = kC[q][0] * u0 + kC[q][1] * u1 + kC[q][2] * u2;
  return kW[q] * rho * (1.0 + 3.0 * cu + 4.5 * cu * cu - 1.5 * (u0 * u0 + u1 * u1 + u2 * u2));
}

/// 2 ε:ε at one node from its pre-collision populations (see FlowField::dissipation).
double local_dissipation(const double (&f)[kQ], const Relaxation& r, const std::array<double, 3>& F) {
  double rho = 0, j[3] = {0, 0, 0};
  for (int q = 0; q < kQ; ++q) {
    rho += f[q];
    for (int a = 0; a < 3; ++a) j[a] += f[q] * kC[q][a];
  }
  const double u[3] = {(j[0] + 0.5 * F[0]) / rho, (j[1] + 0.5 * F[1]) / rho, (j[2] + 0.5 * F[2]) / rho};
  double pi[3][3] = {};
  for (int q = 0; q < kQ; ++q) {
    const double neq = f[q] - equilibrium(q, rho, u[0], u[1], u[2]);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) pi[a][b] += kC[q][a] * kC[q][b] * neq;
  }
  const double scale = -1.5 * r.omega_plus / rho;
  double sum = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) sum += 2.0 * (scale * pi[a][b]) * (scale * pi[a][b]);
  return sum;
}

/// TRT collision (BGK when ω+ = ω-) with Guo forcing on a block of nodes held as buf[q][i]: every
/// operation is a loop over i, which the compiler vectorizes. Writes the moments when asked.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#endif
void collide_block(double (&buf)[kQ][kBlock], std::size_t count, const Relaxation& r, const std::array<double, 3>& F,
                   double* rho_out, double* ux_out, double* uy_out, double* uz_out) {
  double rho[kBlock], u0[kBlock], u1[kBlock], u2[kBlock], uu15[kBlock], uF3[kBlock];
  for (std::size_t i = 0; i < count; ++i) rho[i] = u0[i] = u1[i] = u2[i] = 0;
  for (int q = 0; q < kQ; ++q) {
    const double c0 = kC[q][0], c1 = kC[q][1], c2 = kC[q][2];
    for (std::size_t i = 0; i < count; ++i) {
      rho[i] += buf[q][i];
      u0[i] += c0 * buf[q][i], u1[i] += c1 * buf[q][i], u2[i] += c2 * buf[q][i];
    }
  }
  for (std::size_t i = 0; i < count; ++i) {
    const double inv = 1.0 / rho[i];
    u0[i] = (u0[i] + 0.5 * F[0]) * inv, u1[i] = (u1[i] + 0.5 * F[1]) * inv, u2[i] = (u2[i] + 0.5 * F[2]) * inv;
    uu15[i] = 1.5 * (u0[i] * u0[i] + u1[i] * u1[i] + u2[i] * u2[i]);
    uF3[i] = 3.0 * (u0[i] * F[0] + u1[i] * F[1] + u2[i] * F[2]);
  }
  if (rho_out)
    for (std::size_t i = 0; i < count; ++i) rho_out[i] = rho[i], ux_out[i] = u0[i], uy_out[i] = u1[i], uz_out[i] = u2[i];
  const double wp = r.omega_plus, wm = r.omega_minus, gp = 1 - 0.5 * wp, gm = 1 - 0.5 * wm;
  for (std::size_t i = 0; i < count; ++i)
    buf[0][i] += -wp * (buf[0][i] - kW[0] * rho[i] * (1.0 - uu15[i])) - gp * kW[0] * uF3[i];
  for (int q = 1; q < kQ; q += 2) {
    const double c0 = kC[q][0], c1 = kC[q][1], c2 = kC[q][2], w = kW[q];
    const double cF = c0 * F[0] + c1 * F[1] + c2 * F[2];
    double* fq = buf[q];
    double* fo = buf[q + 1];
    for (std::size_t i = 0; i < count; ++i) {
      const double cu = c0 * u0[i] + c1 * u1[i] + c2 * u2[i];
      const double even_eq = w * rho[i] * (1.0 + 4.5 * cu * cu - uu15[i]), odd_eq = w * rho[i] * 3.0 * cu;
      const double even = 0.5 * (fq[i] + fo[i]), odd = 0.5 * (fq[i] - fo[i]);
      const double d_even = -wp * (even - even_eq) + gp * w * (9.0 * cu * cF - uF3[i]);
      const double d_odd = -wm * (odd - odd_eq) + gm * w * 3.0 * cF;
      fq[i] += d_even + d_odd;
      fo[i] += d_even - d_odd;
    }
  }
}

/// The face nodes the open links take their ghost states from, each once (a face node serves ~5
/// links), with their post-collision state (ρ, u and the 19 populations, refreshed by the update
/// itself while a block is in the cache: gathering them afterwards from 19 strided arrays cost a
/// fifth of the step on the 80³ cell).
struct GhostReferences {
  static constexpr std::size_t kStride = 4 + kQ;  // ρ, u0, u1, u2, f_0 … f_18
  std::vector<std::int32_t> nodes;           // ascending
  std::vector<std::int32_t> of_link;         // open link -> index in `nodes`
  std::vector<double> state;                 // kStride values per reference node
  // for the blocks of the node ranges the update runs over (all nodes, or the interior and the
  // boundary of a rank's slab): block -> first index in `nodes` at or after the block's first node
  // (a search per block cost 4% of the update)
  struct Blocks {
    std::size_t first = 0, end = 0;
    std::vector<std::size_t> start;  // one per block, then one past the last
  };
  std::vector<Blocks> blocks;
  void index_blocks(std::size_t first, std::size_t end) {
    Blocks b{first, end, {}};
    for (std::size_t n0 = first; n0 < end; n0 += kBlock) b.start.push_back(first_at_or_after(n0));
    b.start.push_back(first_at_or_after(end));
    blocks.push_back(std::move(b));
  }
  const std::vector<std::size_t>& starts(std::size_t first, std::size_t end) const {
    for (const Blocks& b : blocks)
      if (b.first == first && b.end == end) return b.start;
    throw std::logic_error("no block index for this node range");
  }

 private:
  std::size_t first_at_or_after(std::size_t node) const {
    return static_cast<std::size_t>(std::lower_bound(nodes.begin(), nodes.end(), static_cast<std::int64_t>(node)) - nodes.begin());
  }
};

GhostReferences ghost_references(const FluidDomain& d) {
  GhostReferences r;
  for (const OpenLink& l : d.open_links) r.nodes.push_back(l.reference);
  std::sort(r.nodes.begin(), r.nodes.end());
  r.nodes.erase(std::unique(r.nodes.begin(), r.nodes.end()), r.nodes.end());
  for (const OpenLink& l : d.open_links)
    r.of_link.push_back(static_cast<std::int32_t>(std::lower_bound(r.nodes.begin(), r.nodes.end(), l.reference) - r.nodes.begin()));
  r.state.resize(GhostReferences::kStride * r.nodes.size());
  r.index_blocks(0, d.updated);
  if (d.interior != d.updated) r.index_blocks(0, d.interior), r.index_blocks(d.interior, d.updated);
  return r;
}

/// Records one reference node's post-collision state from the values `population(q)` (as stored,
/// deviations h_q; the sums run in q order, so both callers give the same bits).
template <class Population>
void record_reference_state(double* state, Population population) {
  double rho = 0, j0 = 0, j1 = 0, j2 = 0;
  for (int q = 0; q < kQ; ++q) {
    const double v = population(q) + kW[q];
    rho += v, j0 += v * kC[q][0], j1 += v * kC[q][1], j2 += v * kC[q][2];
    state[4 + q] = v;
  }
  state[0] = rho, state[1] = j0 / rho, state[2] = j1 / rho, state[3] = j2 / rho;
}

/// The reference states read from the lattice after `steps_done` steps (at the start of a run or a
/// resume; afterwards the update keeps them).
template <class T>
void reference_states_from_lattice(const HugeBuffer<std::uint32_t>& table, std::size_t N, long steps_done, const HugeBuffer<T>& h,
                                   GhostReferences& refs) {
  for (std::size_t r = 0; r < refs.nodes.size(); ++r) {
    const auto ref = static_cast<std::size_t>(refs.nodes[r]);
    record_reference_state(&refs.state[GhostReferences::kStride * r],
                           [&](int q) { return static_cast<double>(h[post_collision_slot(table, N, steps_done, q, ref)]); });
  }
}

/// Ghost populations of the open faces, f_q = f_q^eq(ρ_set, u_ref) + f_q(ref) - f_q^eq(ρ_ref, u_ref),
/// from the reference nodes' post-collision states after `steps_done` steps. Storage holds
/// deviations from the rest state, h_q = f_q - w_q (see solve_flow_stored_as). Where the next step
/// reads them: an odd step reads the ghost slots through the table; an even step reads each open
/// link's own slot q of its node, which no post-collision population occupies after an odd step.
template <class T>
void fill_ghosts(const FluidDomain& d, const FlowSettings& s, long steps_done, const GhostReferences& refs, HugeBuffer<T>& h) {
  const std::size_t N = d.nodes();
  const auto links = static_cast<std::int64_t>(d.open_links.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t g = 0; g < links; ++g) {
    const OpenLink& l = d.open_links[static_cast<std::size_t>(g)];
    const double* m = &refs.state[GhostReferences::kStride * static_cast<std::size_t>(refs.of_link[static_cast<std::size_t>(g)])];
    const double rho_set = l.side == 0 ? s.rho_inlet : s.rho_outlet;
    const std::size_t slot = steps_done % 2 == 0 ? kQ * N + static_cast<std::size_t>(g) : l.q * N + static_cast<std::size_t>(l.node);
    h[slot] = static_cast<T>(equilibrium(l.q, rho_set, m[1], m[2], m[3]) + m[4 + l.q] - equilibrium(l.q, m[0], m[1], m[2], m[3]) - kW[l.q]);
  }
}

/// Rest state; with open faces, the density falls linearly from the inlet ghost plane to the outlet one.
template <class T>
void initialize(const FluidDomain& d, const FlowSettings& s, HugeBuffer<T>& h) {
  const std::size_t N = d.nodes();
  for (std::size_t n = 0; n < N; ++n) {
    double rho = 1.0;
    if (d.open_axis >= 0) {
      const std::array<std::int64_t, 3> x = d.global_position(n);
      const double t = static_cast<double>(x[d.open_axis] + 1) / static_cast<double>(d.whole[d.open_axis] + 1);
      rho = s.rho_inlet + (s.rho_outlet - s.rho_inlet) * t;
    }
    for (int q = 0; q < kQ; ++q) h[q * N + n] = static_cast<T>(kW[q] * (rho - 1.0));
  }
}

}  // namespace

void check_stability(double max_speed, double rho_min, double rho_max, long step) {
  const std::string at = " at step " + std::to_string(step);
  if (!std::isfinite(max_speed) || !std::isfinite(rho_min) || !std::isfinite(rho_max))
    throw std::runtime_error("LBM diverged (non-finite value" + at + "); lower --gradient or raise --tau");
  if (max_speed / std::sqrt(kCs2) > kMaxMach)
    throw std::runtime_error("Mach number " + std::to_string(max_speed / std::sqrt(kCs2)) + " above " + std::to_string(kMaxMach) + at +
                             ": the flow is no longer incompressible; lower --gradient");
  if (rho_min < 0.5 || rho_max > 2.0)
    throw std::runtime_error("density left [0.5, 2]" + at + ": lower --gradient");
}

namespace {

/// What a checkpoint must share with the run that resumes it: the domain (through its neighbour
/// table and open links), the storage precision and every setting that changes the
/// history of the populations.
template <class T>
std::uint64_t run_fingerprint(const FluidDomain& d, const FlowSettings& s, const HugeBuffer<std::uint32_t>& table) {
  const double numbers[] = {s.relaxation.omega_plus, s.relaxation.omega_minus, s.force[0], s.force[1], s.force[2],
                            s.rho_inlet, s.rho_outlet, static_cast<double>(s.axis), static_cast<double>(s.check_every),
                            static_cast<double>(sizeof(T)), static_cast<double>(d.nodes()),
                            s.extrapolate ? 1.0 : 0.0};
  std::uint64_t h = fnv1a(numbers, sizeof numbers);
  h = fnv1a(table.data(), table.size() * sizeof(std::uint32_t), h);
  for (const OpenLink& l : d.open_links) {
    const std::int64_t fields[] = {l.node, l.reference, l.q, l.side};
    h = fnv1a(fields, sizeof fields, h);
  }
  return h;
}

/// The mode extrapolation's state between checks: the measure's history, whether the next check
/// may test convergence, and each node's density and velocity at the last check.
struct Extrapolation {
  GeometricTail tail;
  bool skip_test = false;  // the check after a jump compares with a state that no longer exists
  std::vector<double> last;  // ρ, u0, u1, u2 per node; empty when the extrapolation is off
  std::vector<unsigned char> save() const {
    const GeometricTail::State& t = tail.state();
    std::vector<unsigned char> out(sizeof t + 1 + last.size() * sizeof(double));
    std::memcpy(out.data(), &t, sizeof t);
    out[sizeof t] = skip_test ? 1 : 0;
    if (!last.empty()) std::memcpy(out.data() + sizeof t + 1, last.data(), last.size() * sizeof(double));
    return out;
  }
  bool restore(const std::vector<unsigned char>& bytes) {
    GeometricTail::State t;
    if (bytes.size() != sizeof t + 1 + last.size() * sizeof(double)) return false;
    std::memcpy(&t, bytes.data(), sizeof t);
    tail.restore(t);
    skip_test = bytes[sizeof t] != 0;
    if (!last.empty()) std::memcpy(last.data(), bytes.data() + sizeof t + 1, last.size() * sizeof(double));
    return true;
  }
};

/// Restores `a`, the convergence state and the extrapolation's history from the checkpoint at
/// s.checkpoint_path, if any. Returns the step it was written at (0 when there is none).
/// A decomposed run's ranks each keep their last two checkpoints (the newest at the path, the one
/// before at path + ".prev"), since a kill can fall between two ranks' writes. Returns the file of
/// the newest step every rank holds, or "" when there is none.
std::string agreed_checkpoint(const FlowSettings& s, Communicator& comm) {
  const std::string files[2] = {s.checkpoint_path, s.checkpoint_path + ".prev"};
  std::vector<std::int64_t> steps;
  for (const std::string& f : files) steps.push_back(checkpoint_step(f).value_or(-1));
  std::vector<std::int64_t> all = comm.gather_at_root(steps);
  std::vector<std::int64_t> agreed{-1};
  for (std::size_t i = 0; i < all.size(); ++i) {  // rank 0 only: a step that every rank's pair holds
    bool everywhere = all[i] > agreed[0];
    for (std::size_t r = 0; r < all.size() && everywhere; r += 2) everywhere = all[r] == all[i] || all[r + 1] == all[i];
    if (everywhere) agreed[0] = all[i];
  }
  comm.broadcast(agreed);
  if (agreed[0] < 0) return "";
  // a rank whose newer file no other rank reached drops it, so that its next save keeps the agreed
  // step as the previous generation (else a second kill could leave no step common to all)
  if (steps[0] != agreed[0]) std::filesystem::rename(files[1], files[0]);
  return files[0];
}

template <class T>
long resume_from(const FlowSettings& s, Communicator& comm, std::uint64_t fingerprint, HugeBuffer<T>& a, double& previous, Extrapolation& x) {
  const std::string file = comm.distributed() ? agreed_checkpoint(s, comm) : s.checkpoint_path;
  if (file.empty()) return 0;
  const std::optional<Checkpoint> c = read_checkpoint(file);
  if (!c) return 0;
  if (c->fingerprint != fingerprint || c->element_size != sizeof(T) || c->populations.size() != a.size() * sizeof(T))
    throw InputError(s.checkpoint_path, 0, "the checkpoint was written for another image, axis or solver settings",
                     "run with the same options, or delete the checkpoint to start afresh");
  std::memcpy(a.data(), c->populations.data(), c->populations.size());
  if (!x.restore(c->solver_state))
    throw InputError(s.checkpoint_path, 0, "the checkpoint's solver state does not fit this run", "delete the checkpoint to start afresh");
  if (c->step >= s.max_steps)
    throw InputError(s.checkpoint_path, 0, "the checkpoint is at step " + std::to_string(c->step) + ", not below the step limit",
                     "raise --max-steps to continue the run");
  previous = c->previous;
  return c->step;
}

template <class T>
void save_checkpoint(const FlowSettings& s, const Communicator& comm, std::uint64_t fingerprint, long step, double previous, const HugeBuffer<T>& a,
                     const Extrapolation& x) {
  if (comm.distributed() && std::filesystem::exists(s.checkpoint_path))
    std::filesystem::rename(s.checkpoint_path, s.checkpoint_path + ".prev");
  Checkpoint c;
  c.fingerprint = fingerprint, c.step = step, c.previous = previous, c.element_size = sizeof(T);
  c.populations.resize(a.size() * sizeof(T));
  std::memcpy(c.populations.data(), a.data(), c.populations.size());
  c.solver_state = x.save();
  write_checkpoint(s.checkpoint_path, c);
}

/// Asks for the next block's populations (and, on odd steps, its neighbour indices) ahead of use:
/// the 19 + 19 streams of a block outnumber what the hardware prefetchers follow.
template <class T>
inline void prefetch_block(const HugeBuffer<std::uint32_t>& table, const HugeBuffer<T>& h, std::size_t N, std::size_t n0, std::size_t count, bool odd) {
  constexpr std::size_t per_line = 64 / sizeof(T);
  for (int q = 0; q < kQ; ++q) {
    if (odd) {
      // the indices two blocks ahead, the populations they point to one block ahead
      const std::uint32_t* from = &table[q * N + n0];
      if (n0 + 2 * kBlock < N)
        for (std::size_t i = 0; i < kBlock; i += 16) __builtin_prefetch(&from[i + kBlock]);
      for (std::size_t i = 0; i < count; i += per_line) __builtin_prefetch(&h[from[i]], 1);
    } else {
      for (std::size_t i = 0; i < count; i += per_line) __builtin_prefetch(&h[q * N + n0 + i], 1);
    }
  }
}

/// One update of every node, in place (the AA pattern of Bailey, Myre, Walsh, Lilja & Saar 2009,
/// "Accelerating lattice Boltzmann fluid flow simulations using graphics processors", ICPP; one
/// lattice instead of two). Step `step` even: each node reads its own slots q, collides and writes
/// population q to its own slot opposite(q), so it touches no neighbour and needs no index. Step
/// odd: each node reads population q from table[q][node] and writes it to table[opposite(q)][node]
/// (see odd_step_table). In either step every slot is read and then written by one node only, so the
/// blocks run in parallel without races and the result does not depend on the thread count.
/// Blocks of nodes: one direction at a time into a small buffer, the collision vectorized over it,
/// one direction at a time back (two memory streams per phase instead of 57 at once, which the
/// hardware prefetchers cannot follow).
template <class T>
void update_in_place(const FluidDomain& d, const FlowSettings& s, const HugeBuffer<std::uint32_t>& table, long step, bool record,
                     std::size_t first, std::size_t end, HugeBuffer<T>& h, GhostReferences& refs, FlowField& out) {
  const std::size_t N = d.nodes(), blocks = (end - first + kBlock - 1) / kBlock;
  const bool odd = step % 2 != 0;
  const std::vector<std::size_t>& ref_start = refs.starts(first, end);
#pragma omp parallel for schedule(static)
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    const std::size_t n0 = first + blk * kBlock, count = std::min(kBlock, end - n0);
    double buf[kQ][kBlock];
    if (blk + 1 < blocks) prefetch_block(table, h, N, n0 + kBlock, std::min(kBlock, end - n0 - kBlock), odd);
    for (int q = 0; q < kQ; ++q) {
      const double w = kW[q];
      if (odd) {
        const std::uint32_t* from = &table[q * N + n0];
        for (std::size_t i = 0; i < count; ++i) buf[q][i] = static_cast<double>(h[from[i]]) + w;
      } else {
        const T* from = &h[q * N + n0];
        for (std::size_t i = 0; i < count; ++i) buf[q][i] = static_cast<double>(from[i]) + w;
      }
    }
    if (record)
      collide_block(buf, count, s.relaxation, s.force, &out.rho[n0], &out.ux[n0], &out.uy[n0], &out.uz[n0]);
    else
      collide_block(buf, count, s.relaxation, s.force, nullptr, nullptr, nullptr, nullptr);
    for (std::size_t r = ref_start[blk], r_end = ref_start[blk + 1]; r < r_end; ++r) {
      const std::size_t i = static_cast<std::size_t>(refs.nodes[r]) - n0;
      record_reference_state(&refs.state[GhostReferences::kStride * r], [&](int q) { return static_cast<double>(static_cast<T>(buf[q][i] - kW[q])); });
    }
    for (int q = 0; q < kQ; ++q) {
      const double w = kW[q];
      if (odd) {
        const std::uint32_t* to = &table[static_cast<std::size_t>(opposite(q)) * N + n0];
        for (std::size_t i = 0; i < count; ++i) h[to[i]] = static_cast<T>(buf[q][i] - w);
      } else {
        T* to = &h[static_cast<std::size_t>(opposite(q)) * N + n0];
        for (std::size_t i = 0; i < count; ++i) to[i] = static_cast<T>(buf[q][i] - w);
      }
    }
  }
}

/// The halo exchange of a decomposed domain (FluidDomain::peers): before an odd step, the
/// populations our nodes streamed out after the even one go to the peers' halo copies; before an
/// even step, what the peers' nodes wrote into their copies of ours comes back. start() packs and
/// posts (the interior update runs meanwhile), finish() waits and unpacks.
template <class T>
class HaloExchange {
 public:
  HaloExchange(const FluidDomain& d, Communicator* comm) : d_(d), comm_(comm), out_(d.peers.size()), in_(d.peers.size()) {}
  bool active() const { return comm_ != nullptr && !d_.peers.empty(); }
  void start(long step, const HugeBuffer<T>& h) {
    const bool odd = step % 2 != 0;
    transfers_.clear();
    for (std::size_t p = 0; p < d_.peers.size(); ++p) {
      const HaloPeer& peer = d_.peers[p];
      const std::vector<std::uint32_t>& from = odd ? peer.owned_slots : peer.halo_slots;
      out_[p].resize(from.size());
      for (std::size_t i = 0; i < from.size(); ++i) out_[p][i] = h[from[i]];
      in_[p].resize(odd ? peer.halo_slots.size() : peer.owned_slots.size());
      transfers_.push_back(Transfer{peer.rank, 0, out_[p].data(), out_[p].size() * sizeof(T), in_[p].data(), in_[p].size() * sizeof(T)});
    }
    comm_->start(transfers_);
  }
  void finish(long step, HugeBuffer<T>& h) {
    comm_->wait();
    const bool odd = step % 2 != 0;
    for (std::size_t p = 0; p < d_.peers.size(); ++p) {
      const std::vector<std::uint32_t>& to = odd ? d_.peers[p].halo_slots : d_.peers[p].owned_slots;
      for (std::size_t i = 0; i < to.size(); ++i) h[to[i]] = in_[p][i];
    }
  }
  /// Both at once, where nothing can overlap.
  void exchange(long step, HugeBuffer<T>& h) {
    if (!active()) return;
    start(step, h);
    finish(step, h);
  }

 private:
  const FluidDomain& d_;
  Communicator* comm_;
  std::vector<std::vector<T>> out_, in_;
  std::vector<Transfer> transfers_;
};

/// One step: the ghosts of the open faces, then the nodes that read no halo while the halo
/// travels, then the others.
template <class T>
void step_once(const FluidDomain& d, const FlowSettings& s, const HugeBuffer<std::uint32_t>& table, long step, bool record,
               HugeBuffer<T>& h, GhostReferences& refs, HaloExchange<T>& halo, FlowField& out) {
  if (!d.open_links.empty()) fill_ghosts(d, s, step - 1, refs, h);
  if (!halo.active()) {
    update_in_place(d, s, table, step, record, 0, d.updated, h, refs, out);
    return;
  }
  halo.start(step, h);
  update_in_place(d, s, table, step, record, 0, d.interior, h, refs, out);
  halo.finish(step, h);
  update_in_place(d, s, table, step, record, d.interior, d.updated, h, refs, out);
}

/// At a check after `steps` steps: jumps the lattice along the slowest mode when the mean velocity
/// `now` has converged geometrically over the last checks and the jump is worth more than one check
/// (then the history starts afresh and the next check does not test convergence), and keeps each
/// node's ρ and u (from `out`) for the next check. The jump adds factor × the change of each
/// population's equilibrium since the last check. Returns whether it jumped.
template <class T>
bool jump_along_slowest_mode(Extrapolation& x, double now, double relative_change, double tolerance, const HugeBuffer<std::uint32_t>& table,
                             long steps, std::size_t updated, const FlowField& out, HugeBuffer<T>& h) {
  const std::size_t N = out.rho.size();
  const double factor = x.tail.observe(now);
  const bool jump = factor > 0 && relative_change * factor / (1 + factor) > tolerance;
  const auto n = static_cast<std::int64_t>(updated);
  if (jump) {
    x.tail.reset();
    x.skip_test = true;
#pragma omp parallel for schedule(static)
    for (std::int64_t ii = 0; ii < n; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      const double* was = &x.last[4 * i];
      for (int q = 0; q < kQ; ++q) {
        const double change = equilibrium(q, out.rho[i], out.ux[i], out.uy[i], out.uz[i]) - equilibrium(q, was[0], was[1], was[2], was[3]);
        T& slot = h[post_collision_slot(table, N, steps, q, i)];
        slot = static_cast<T>(static_cast<double>(slot) + factor * change);
      }
    }
  }
#pragma omp parallel for schedule(static)
  for (std::int64_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    double* keep = &x.last[4 * i];
    keep[0] = out.rho[i], keep[1] = out.ux[i], keep[2] = out.uy[i], keep[3] = out.uz[i];
  }
  return jump;
}

// Populations are stored as deviations from the rest state, h_q = f_q - w_q: for T = float that
// keeps the small velocity-carrying part in the mantissa instead of the O(w_q) offset (the collision
// itself runs in double). Deviations stream and bounce back like populations (w_q = w_opposite(q)).
// Where a population lies depends on the parity of the steps done (post_collision_slot); the
// checkpoint stores the lattice as it is, with its step.
template <class T>
FlowField solve_flow_stored_as(const FluidDomain& d, const FlowSettings& s) {
  const std::size_t N = d.nodes();
  const HugeBuffer<std::uint32_t> table = odd_step_table(d);
  HugeBuffer<T> h(kQ * N + d.open_links.size());
  initialize(d, s, h);  // the rest state is symmetric in q and opposite(q): valid as the state after 0 steps
  FlowField out;
  out.rho.assign(N, 1.0), out.ux.assign(N, 0.0), out.uy.assign(N, 0.0), out.uz.assign(N, 0.0);
  double previous = 0;
  const bool open = !d.open_links.empty();
  SerialCommunicator serial;
  Communicator& comm = s.comm ? *s.comm : serial;
  HaloExchange<T> halo(d, s.comm);
  GhostReferences refs = ghost_references(d);
  const bool checkpoints = !s.checkpoint_path.empty();
  const std::uint64_t fingerprint = checkpoints ? run_fingerprint<T>(d, s, table) : 0;
  Extrapolation extrapolation;
  if (s.extrapolate) extrapolation.last.resize(4 * N);
  if (checkpoints && s.resume) out.resumed_from = resume_from(s, comm, fingerprint, h, previous, extrapolation);
  reference_states_from_lattice(table, N, out.resumed_from, h, refs);
  auto last_save = std::chrono::steady_clock::now();
  for (out.steps = out.resumed_from + 1; out.steps <= s.max_steps; ++out.steps, ++out.steps_run) {
    const bool record = out.steps % s.check_every == 0;
    step_once(d, s, table, out.steps, record, h, refs, halo, out);
    if (!record) continue;
    ExactSum sum[3];
    double extremes[4] = {0, -1e300, -1e300, 0};  // max speed, max ρ, -min ρ, any non-finite value (1)
    for (std::size_t n = 0; n < d.updated; ++n) {
      const double speed = std::sqrt(out.ux[n] * out.ux[n] + out.uy[n] * out.uy[n] + out.uz[n] * out.uz[n]);
      if (!std::isfinite(speed) || !std::isfinite(out.rho[n])) {
        extremes[3] = 1;  // std::max drops NaN, and the fixed-point sum cannot hold it
        continue;
      }
      sum[0].add(out.ux[n]), sum[1].add(out.uy[n]), sum[2].add(out.uz[n]);
      extremes[0] = std::max(extremes[0], speed);
      extremes[1] = std::max(extremes[1], out.rho[n]), extremes[2] = std::max(extremes[2], -out.rho[n]);
    }
    sum_over_ranks(sum, comm);
    comm.max(extremes);
    const double vmax = extremes[3] > 0 ? std::numeric_limits<double>::quiet_NaN() : extremes[0];
    check_stability(vmax, -extremes[2], extremes[1], out.steps);
    for (int c = 0; c < 3; ++c) out.superficial[c] = sum[c].value() / static_cast<double>(d.voxels());
    out.max_speed = vmax;
    const double now = out.superficial[s.axis];
    out.relative_change = std::abs(now - previous) / std::max(std::abs(now), 1e-300);
    previous = now;
    if (s.on_check) s.on_check(out.steps, out.relative_change);
    if (!extrapolation.skip_test && out.relative_change < s.tolerance) {
      out.converged = true;
      ++out.steps_run;
      break;
    }
    extrapolation.skip_test = false;
    if (s.extrapolate && jump_along_slowest_mode(extrapolation, now, out.relative_change, s.tolerance, table, out.steps, d.updated, out, h)) {
      reference_states_from_lattice(table, N, out.steps, h, refs);
      ++out.extrapolations;
    }
    const auto now_t = std::chrono::steady_clock::now();
    double due = std::chrono::duration<double>(now_t - last_save).count() >= s.checkpoint_interval_s ? 1 : 0;
    comm.max(std::span<double>(&due, 1));  // every rank saves at the same step
    if (checkpoints && due > 0) {
      save_checkpoint(s, comm, fingerprint, out.steps, previous, h, extrapolation);
      last_save = now_t;
    }
  }
  out.steps = std::min(out.steps, s.max_steps);
  // dissipation from the populations the next step would collide (fixed node order: deterministic)
  if (open) fill_ghosts(d, s, out.steps, refs, h);
  halo.exchange(out.steps + 1, h);
  out.node_dissipation.resize(d.updated);
  ExactSum dissipation[1];
  for (std::size_t n = 0; n < d.updated; ++n) {
    double f[kQ];
    for (int q = 0; q < kQ; ++q) f[q] = static_cast<double>(h[pre_collision_slot(table, N, out.steps, q, n)]) + kW[q];
    out.node_dissipation[n] = local_dissipation(f, s.relaxation, s.force);
    dissipation[0].add(out.node_dissipation[n]);
  }
  sum_over_ranks(dissipation, comm);
  out.dissipation = dissipation[0].value();
  return out;
}

}  // namespace

FlowField solve_flow(const FluidDomain& d, const FlowSettings& s) {
  return s.precision == Precision::single ? solve_flow_stored_as<float>(d, s) : solve_flow_stored_as<double>(d, s);
}

double driving_gradient(const FlowSettings& s, const FluidDomain& d) {
  double g = s.force[s.axis];
  if (d.open_axis == s.axis) g += kCs2 * (s.rho_inlet - s.rho_outlet) / static_cast<double>(d.whole[s.axis] + 1);
  return g;
}

double permeability_from_dissipation(const FlowField& flow, const FlowSettings& s, const FluidDomain& d) {
  const double nu = s.relaxation.viscosity(), g = driving_gradient(s, d);
  return nu * nu * flow.dissipation / (g * g * static_cast<double>(d.voxels()));
}

double permeability_lattice(const FlowField& flow, const FlowSettings& s, const FluidDomain& d) {
  return s.relaxation.viscosity() * flow.superficial[s.axis] / driving_gradient(s, d);
}

}  // namespace shearperm::lbm
