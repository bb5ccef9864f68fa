// The in-place AA update of lbm/flow_solver.cpp against an independent reference: a plain
// two-lattice D3Q19 kernel written here from the equations, not from the solver.
//
// The reference (Krüger, Kusumoto, Kuzmin, Shardt, Silva & Viggen 2017, "The Lattice Boltzmann
// Method", Springer):
//  - the D3Q19 set built from its definition (c ∈ {-1, 0, 1}³ with |c|² ≤ 2; w = 1/3, 1/18, 1/36 for
//    |c|² = 0, 1, 2; Table 3.3), in its own order, the opposite direction found by searching -c;
//  - pull streaming between two full lattices A -> B (§3.3.2, Eq. 3.9 read backwards:
//    f_q(x, t + 1) = f*_q(x - c_q, t)), periodic axes wrapped, the outside of a non-periodic axis wall;
//  - half-way bounce-back (§5.3.3, Eq. 5.26): where x - c_q is solid, f_q(x, t + 1) = f*_q̄(x, t);
//  - density ρ = Σ f, velocity u = (Σ c f + F/2) / ρ (Guo, Zheng & Shi 2002, Phys. Rev. E 65:046308;
//    Krüger Eq. 6.23); second-order equilibrium (Eq. 3.54);
//  - Guo's source S_q = w_q [3 (c_q - u) + 9 (c_q · u) c_q] · F (Krüger Eq. 6.25);
//  - TRT (Ginzburg 2008; Krüger §10.7.2, Eqs. 10.42-10.45): with f±_q = (f_q ± f_q̄)/2 and the same split of
//    f^eq and S, f*_q = f_q - ω+ (f+ - f+eq) - ω- (f- - f-eq) + (1 - ω+/2) S+ + (1 - ω-/2) S-; BGK is ω+ = ω-.
//
// The solver stores one lattice (the AA pattern: Bailey, Myre, Walsh, Lilja & Saar 2009, ICPP; Geier &
// Schönherr 2017, Computation 5:19). After an even number of steps the post-collision population q of
// node x sits in x's own array q̄ ("swapped"); after an odd number the streamed (next pre-collision)
// population q of x sits in x's own array q (the natural order). The checkpoint file holds the lattice
// as stored, so both layouts are compared population by population, and the moments the solver
// records at step N and the dissipation it reads out after N steps (pre_collision_slot) are compared
// for even and odd N: the odd-step read-out is exercised here, not only through a checkpoint resume.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>

#include "lbm/checkpoint.hpp"
#include "lbm/collision.hpp"
#include "lbm/d3q19.hpp"
#include "lbm/flow_solver.hpp"

using namespace shearperm::lbm;

namespace {

/// D3Q19 from its definition, in the reference's own order (z slowest, x fastest over {-1, 0, 1}).
struct RefLattice {
  std::vector<std::array<int, 3>> c;
  std::vector<double> w;
  std::vector<int> opp;
  RefLattice() {
    for (int z = -1; z <= 1; ++z)
      for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x) {
          const int m = x * x + y * y + z * z;
          if (m > 2) continue;
          c.push_back({x, y, z});
          w.push_back(m == 0 ? 1.0 / 3.0 : m == 1 ? 1.0 / 18.0 : 1.0 / 36.0);
        }
    for (const auto& v : c)
      opp.push_back(static_cast<int>(std::find(c.begin(), c.end(), std::array<int, 3>{-v[0], -v[1], -v[2]}) - c.begin()));
  }
  int size() const { return static_cast<int>(c.size()); }
  int index_of(const std::array<int, 3>& v) const { return static_cast<int>(std::find(c.begin(), c.end(), v) - c.begin()); }
};

struct Geometry {
  std::array<std::int64_t, 3> n;
  std::vector<std::uint8_t> solid;
  std::array<bool, 3> periodic;
  std::int64_t voxel(std::int64_t i, std::int64_t j, std::int64_t k) const { return i + n[0] * (j + n[1] * k); }
};

/// 7 x 6 x 5 (two blocks of the solver's 128 nodes, the second partial), periodic in x and y, walls
/// beyond z = 0 and z = 4, six solid voxels inside (one touching the low wall, an edge-connected pair).
Geometry small_geometry() {
  Geometry g{{7, 6, 5}, std::vector<std::uint8_t>(7 * 6 * 5, 0), {true, true, false}};
  for (const auto& v : std::vector<std::array<int, 3>>{{2, 2, 2}, {3, 3, 2}, {5, 1, 0}, {0, 4, 3}, {6, 4, 3}, {4, 0, 1}})
    g.solid[static_cast<std::size_t>(g.voxel(v[0], v[1], v[2]))] = 255;
  return g;
}

/// What the reference gives after `steps` steps (fields over all voxels, x fastest).
struct RefState {
  std::vector<double> rho, u[3];            // moments of the pre-collision populations of step `steps`
  std::vector<std::vector<double>> post;    // [q][voxel] post-collision after `steps` steps
  std::vector<std::vector<double>> next;    // [q][voxel] streamed: pre-collision of step steps + 1
};

/// Pull streaming with half-way bounce-back from `post` into `pre` (fluid voxels only).
void stream(const RefLattice& L, const Geometry& g, const std::vector<std::vector<double>>& post, std::vector<std::vector<double>>& pre) {
  for (std::int64_t k = 0; k < g.n[2]; ++k)
    for (std::int64_t j = 0; j < g.n[1]; ++j)
      for (std::int64_t i = 0; i < g.n[0]; ++i) {
        const std::int64_t x = g.voxel(i, j, k);
        if (g.solid[static_cast<std::size_t>(x)]) continue;
        const std::int64_t at[3] = {i, j, k};
        for (int q = 0; q < L.size(); ++q) {
          std::int64_t y[3];
          bool wall = false;
          for (int a = 0; a < 3; ++a) {
            y[a] = at[a] - L.c[q][a];
            if (y[a] < 0 || y[a] >= g.n[a]) {
              if (g.periodic[a]) y[a] = (y[a] + g.n[a]) % g.n[a];
              else wall = true;
            }
          }
          const std::int64_t from = wall ? -1 : g.voxel(y[0], y[1], y[2]);
          wall = wall || g.solid[static_cast<std::size_t>(from)];
          pre[q][static_cast<std::size_t>(x)] = wall ? post[L.opp[q]][static_cast<std::size_t>(x)] : post[q][static_cast<std::size_t>(from)];
        }
      }
}

RefState reference_run(const Geometry& g, double omega_plus, double omega_minus, const std::array<double, 3>& F, long steps) {
  const RefLattice L;
  const std::size_t V = g.solid.size();
  const int Q = L.size();
  RefState s;
  s.post.assign(Q, std::vector<double>(V, 0.0));
  for (int q = 0; q < Q; ++q) std::fill(s.post[q].begin(), s.post[q].end(), L.w[q]);  // rest, ρ = 1
  std::vector<std::vector<double>> pre(Q, std::vector<double>(V, 0.0));
  s.rho.assign(V, 0.0);
  for (auto& u : s.u) u.assign(V, 0.0);
  std::vector<double> f(Q), feq(Q), S(Q);
  for (long t = 1; t <= steps; ++t) {
    stream(L, g, s.post, pre);
    for (std::size_t x = 0; x < V; ++x) {
      if (g.solid[x]) continue;
      double rho = 0, j[3] = {0, 0, 0};
      for (int q = 0; q < Q; ++q) {
        f[q] = pre[q][x];
        rho += f[q];
        for (int a = 0; a < 3; ++a) j[a] += L.c[q][a] * f[q];
      }
      double u[3];
      for (int a = 0; a < 3; ++a) u[a] = (j[a] + 0.5 * F[a]) / rho;
      s.rho[x] = rho;
      for (int a = 0; a < 3; ++a) s.u[a][x] = u[a];
      const double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
      for (int q = 0; q < Q; ++q) {
        const double cu = L.c[q][0] * u[0] + L.c[q][1] * u[1] + L.c[q][2] * u[2];
        feq[q] = L.w[q] * rho * (1 + cu / kCs2 + cu * cu / (2 * kCs2 * kCs2) - uu / (2 * kCs2));
        double term = 0;
        for (int a = 0; a < 3; ++a) term += ((L.c[q][a] - u[a]) / kCs2 + cu * L.c[q][a] / (kCs2 * kCs2)) * F[a];
        S[q] = L.w[q] * term;
      }
      for (int q = 0; q < Q; ++q) {
        const int b = L.opp[q];
        const double fp = 0.5 * (f[q] + f[b]), fm = 0.5 * (f[q] - f[b]);
        const double ep = 0.5 * (feq[q] + feq[b]), em = 0.5 * (feq[q] - feq[b]);
        const double sp = 0.5 * (S[q] + S[b]), sm = 0.5 * (S[q] - S[b]);
        s.post[q][x] = f[q] - omega_plus * (fp - ep) - omega_minus * (fm - em) + (1 - 0.5 * omega_plus) * sp + (1 - 0.5 * omega_minus) * sm;
      }
    }
  }
  s.next.assign(Q, std::vector<double>(V, 0.0));
  stream(L, g, s.post, s.next);
  return s;
}

/// 2 ε:ε from pre-collision populations, ε = -3ω+/(2ρ) Σ c c (f - f^eq) (flow_solver.hpp, FlowField::dissipation).
double reference_dissipation(const RefLattice& L, const std::vector<std::vector<double>>& pre, std::size_t x, double omega_plus,
                             const std::array<double, 3>& F) {
  double rho = 0, j[3] = {0, 0, 0};
  for (int q = 0; q < L.size(); ++q) {
    rho += pre[q][x];
    for (int a = 0; a < 3; ++a) j[a] += L.c[q][a] * pre[q][x];
  }
  double u[3], uu = 0;
  for (int a = 0; a < 3; ++a) u[a] = (j[a] + 0.5 * F[a]) / rho, uu += u[a] * u[a];
  double pi[3][3] = {};
  for (int q = 0; q < L.size(); ++q) {
    const double cu = L.c[q][0] * u[0] + L.c[q][1] * u[1] + L.c[q][2] * u[2];
    const double neq = pre[q][x] - L.w[q] * rho * (1 + 3 * cu + 4.5 * cu * cu - 1.5 * uu);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) pi[a][b] += L.c[q][a] * L.c[q][b] * neq;
  }
  double sum = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) sum += 2 * std::pow(-1.5 * omega_plus / rho * pi[a][b], 2);
  return sum;
}

struct Case {
  const char* name;
  Relaxation relaxation;
  long steps;
};

// Measured worst differences (g++ 12 -O3, the solver's collision in its target_clones variant for
// this CPU), over the five cases below: populations 1.5e-15 of their own value, velocities 6.3e-14
// of the largest speed (2.3e-14 to 4.3e-14 after 60 steps), density 6.7e-16, node dissipation 3.9e-13
// of its largest value (8.4e-14 after 60 steps). The bounds are about three times those: rounding
// only (a wrong index, weight or forcing factor moves these numbers by 1e-6 to 1e-1).
constexpr double kPopulationTolerance = 5e-15, kVelocityTolerance = 2e-13, kDensityTolerance = 2e-15, kDissipationTolerance = 1.2e-12;

void compare_with_reference(const Case& c) {
  const Geometry g = small_geometry();
  const FluidDomain d = build_fluid_domain(g.n, g.solid, g.periodic);
  const std::array<double, 3> F{4e-4, -1.6e-4, 0.9e-4};  // max |u| 0.004-0.009 after 60 steps (Mach < 0.02)
  const auto path = std::filesystem::temp_directory_path() / ("shearperm_refkernel_" + std::to_string(::getpid()));
  std::filesystem::remove(path);
  FlowSettings s;
  s.relaxation = c.relaxation;
  s.force = F;
  s.max_steps = c.steps;
  s.check_every = c.steps;  // the one check records the moments of step N and writes the lattice
  s.tolerance = -1;         // never converged: the run ends at max_steps
  s.extrapolate = false;
  s.checkpoint_path = path.string();
  s.checkpoint_interval_s = 0;
  const FlowField flow = solve_flow(d, s);
  ASSERT_EQ(flow.steps, c.steps);
  const auto ck = read_checkpoint(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(ck.has_value());
  ASSERT_EQ(ck->step, c.steps);
  ASSERT_EQ(ck->element_size, sizeof(double));
  const std::size_t N = d.nodes();
  ASSERT_EQ(ck->populations.size(), kQ * N * sizeof(double));
  std::vector<double> h(kQ * N);
  std::memcpy(h.data(), ck->populations.data(), ck->populations.size());

  const RefState ref = reference_run(g, c.relaxation.omega_plus, c.relaxation.omega_minus, F, c.steps);
  const RefLattice L;
  // scales for the relative differences
  double u_max = 0, diss_max = 0;
  for (std::size_t n = 0; n < N; ++n) {
    const auto x = static_cast<std::size_t>(d.voxel_of_node[n]);
    u_max = std::max(u_max, std::hypot(ref.u[0][x], ref.u[1][x], ref.u[2][x]));
    diss_max = std::max(diss_max, reference_dissipation(L, ref.next, x, c.relaxation.omega_plus, F));
  }
  ASSERT_GT(u_max, 0.4 * std::hypot(F[0], F[1], F[2])) << "the force has acted";
  double worst_h = 0, worst_u = 0, worst_rho = 0, worst_diss = 0;
  const bool odd = c.steps % 2 != 0;
  for (std::size_t n = 0; n < N; ++n) {
    const auto x = static_cast<std::size_t>(d.voxel_of_node[n]);
    for (int q = 0; q < kQ; ++q) {
      const int r = L.index_of(kC[q]);
      const int r_bar = L.opp[r];
      // even N: array q of node x holds the post-collision population q̄ (swapped); odd N: the
      // population q that x will read next (natural order). Stored as deviations h = f - w.
      const double expected = odd ? ref.next[r][x] : ref.post[r_bar][x];
      worst_h = std::max(worst_h, std::abs(h[q * N + n] + kW[q] - expected) / expected);
    }
    worst_rho = std::max(worst_rho, std::abs(flow.rho[n] - ref.rho[x]));
    worst_u = std::max({worst_u, std::abs(flow.ux[n] - ref.u[0][x]) / u_max, std::abs(flow.uy[n] - ref.u[1][x]) / u_max,
                        std::abs(flow.uz[n] - ref.u[2][x]) / u_max});
    worst_diss = std::max(worst_diss, std::abs(flow.node_dissipation[n] - reference_dissipation(L, ref.next, x, c.relaxation.omega_plus, F)) / diss_max);
  }
  std::printf("[ reference ] %s, %ld steps: populations %.1e, velocity %.1e, density %.1e, dissipation %.1e (max |u| %.2e)\n", c.name,
              c.steps, worst_h, worst_u, worst_rho, worst_diss, u_max);
  EXPECT_LT(worst_h, kPopulationTolerance) << c.name << ", " << c.steps << " steps: populations";
  EXPECT_LT(worst_u, kVelocityTolerance) << c.name << ", " << c.steps << " steps: velocity";
  EXPECT_LT(worst_rho, kDensityTolerance) << c.name << ", " << c.steps << " steps: density";
  EXPECT_LT(worst_diss, kDissipationTolerance) << c.name << ", " << c.steps << " steps: dissipation";
}

}  // namespace

TEST(ReferenceKernel, LatticeFromItsDefinitionIsTheSolversSet) {
  const RefLattice L;
  ASSERT_EQ(L.size(), kQ);
  for (int q = 0; q < kQ; ++q) {
    const int r = L.index_of(kC[q]);
    ASSERT_LT(r, kQ) << "velocity " << q << " is not a D3Q19 vector";
    EXPECT_EQ(kW[q], L.w[r]) << q;
    EXPECT_EQ(L.index_of(kC[opposite(q)]), L.opp[r]) << q;
  }
}

// Even and odd step counts, BGK and TRT (Λ = 1/4, so that ω- differs from ω+ and from the default 3/16).
TEST(ReferenceKernel, InPlaceUpdateEqualsTwoLatticeReferenceAtEvenAndOddSteps) {
  for (const Case& c : {Case{"BGK tau 0.8", bgk(0.8), 60}, Case{"BGK tau 0.8", bgk(0.8), 61}, Case{"TRT tau 1.3", trt(1.3, 0.25), 60},
                        Case{"TRT tau 1.3", trt(1.3, 0.25), 61}, Case{"TRT tau 0.7", trt(0.7, 0.25), 1}})
    compare_with_reference(c);
}
