// Body-force driven flows with analytic permeabilities: plane Poiseuille (k = H²/12) and the square
// duct (k = 0.0351443 L², series solution, e.g. White, "Viscous Fluid Flow", Eq. 3-48).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "lbm/flow_solver.hpp"
#include "lbm/d3q19.hpp"

using namespace shearperm::lbm;

namespace {

/// A channel of H fluid rows along y between two solid rows; periodic in x and z (one node each).
FluidDomain plane_channel(int H) {
  const std::array<std::int64_t, 3> n{1, H + 2, 1};
  std::vector<std::uint8_t> solid(static_cast<std::size_t>(H + 2), 0);
  solid.front() = solid.back() = 255;
  return build_fluid_domain(n, solid, {true, true, true});
}

/// A square duct of L x L fluid nodes along x, walls outside the image (non-periodic y, z).
FluidDomain square_duct(int L) {
  const std::array<std::int64_t, 3> n{1, L, L};
  return build_fluid_domain(n, std::vector<std::uint8_t>(static_cast<std::size_t>(L * L), 0), {true, false, false});
}

double channel_k(const FluidDomain& d, const Relaxation& r) {
  FlowSettings s;
  s.relaxation = r;
  s.force = {1e-6, 0, 0};
  s.tolerance = 1e-11;
  s.max_steps = 400000;
  const FlowField flow = solve_flow(d, s);
  EXPECT_TRUE(flow.converged);
  // superficial velocity over the image, converted to the mean over the fluid cross-section
  return permeability_lattice(flow, s, d) * static_cast<double>(d.voxels()) / static_cast<double>(d.nodes());
}

}  // namespace

TEST(Lattice, OppositeDirectionsAndWeights) {
  double sum = 0;
  for (int q = 0; q < 19; ++q) {
    sum += kW[q];
    for (int a = 0; a < 3; ++a) EXPECT_EQ(kC[opposite(q)][a], -kC[q][a]);
  }
  EXPECT_NEAR(sum, 1.0, 1e-15);
}

// TRT with Λ = 3/16 and half-way bounce-back is exact for Poiseuille flow at any width and any τ:
// the nodal velocities are the parabola u(y) = F y (H - y) / (2ν) at y = ½ … H - ½, whose nodal mean
// (the midpoint rule of the parabola) gives k = (H² + ½) / 12 exactly.
double nodal_poiseuille_k(int H) { return (H * H + 0.5) / 12.0; }

TEST(PlanePoiseuille, TrtIsExactAtEveryWidth) {
  for (int H : {4, 8, 16}) {
    const double k = channel_k(plane_channel(H), trt(0.8));
    const double exact = nodal_poiseuille_k(H);
    std::printf("[ Poiseuille ] TRT H = %2d: k / ((H² + ½)/12) - 1 = %+.2e\n", H, k / exact - 1);
    EXPECT_NEAR(k, exact, 1e-11 * exact) << H;  // the README's "exact, 1e-11"
  }
}

// BGK (TRT with Λ = (τ - ½)²) puts the wall τ-dependently off the half-way point: bounce-back adds
// a uniform slip u_s = F (16Λ - 3) / (24 ν) to the nodal parabola (the Λ-dependence of bounce-back in
// Ginzburg & d'Humières, Phys. Rev. E 68, 066614, 2003), so k = (H² + ½ + (16Λ - 3)/2) / 12: an error
// (16Λ - 3) / (2H² + 1), exactly second order in H, zero at Λ = 3/16 (τ = ½ + √(3/16)).
double bgk_poiseuille_k(int H, double tau) {
  const double magic = (tau - 0.5) * (tau - 0.5);
  return (H * H + 0.5 + (16 * magic - 3) / 2) / 12.0;
}

TEST(PlanePoiseuille, BgkErrorIsSecondOrderInWidth) {
  const double stated[3] = {0.394, 0.101, 0.0253};  // the README's +39%, +10%, +2.5% at τ = 1.5, to these digits
  int i = 0;
  for (int H : {4, 8, 16}) {
    const double error = channel_k(plane_channel(H), bgk(1.5)) / nodal_poiseuille_k(H) - 1;
    std::printf("[ Poiseuille ] BGK tau 1.5, H = %2d: error %+.3e\n", H, error);
    EXPECT_NEAR(error, stated[i++], 0.0005) << H;
    for (double tau : {0.8, 1.0, 1.5}) {
      const double k = channel_k(plane_channel(H), bgk(tau));
      EXPECT_NEAR(k, bgk_poiseuille_k(H, tau), 1e-9 * k) << "H " << H << ", tau " << tau;
    }
  }
  // BGK at τ = ½ + √(3/16) has Λ = 3/16 and is exact too
  EXPECT_NEAR(channel_k(plane_channel(8), bgk(0.5 + std::sqrt(3.0 / 16.0))), nodal_poiseuille_k(8), 1e-11 * nodal_poiseuille_k(8));
}

TEST(SquareDuct, TrtConvergesSecondOrderToSeriesSolution) {
  const double exact = 0.0351443;  // k / L²
  const double stated[3] = {0.014, 0.0037, 0.00094};  // the README's +1.4%, +0.37%, +0.094%, to these digits
  double previous = 0;
  int i = 0;
  for (int L : {8, 16, 32}) {
    const double error = channel_k(square_duct(L), trt(1.0)) / (exact * L * L) - 1;
    std::printf("[ duct ] TRT L = %2d: k / (0.0351443 L²) - 1 = %+.3e\n", L, error);
    EXPECT_NEAR(error, stated[i], 0.05 * stated[i]) << L;
    ++i;
    if (previous != 0) {
      EXPECT_NEAR(previous / error, 4.0, 0.2) << "second order";
    }
    previous = error;
  }
}

// TRT: k independent of τ over [0.6, 1.5] (the README's 2e-8); BGK's τ dependence on the duct, its
// −0.57% at 0.6 and +2.53% at 1.5 (regression values: no closed form for the duct).
TEST(SquareDuct, TrtPermeabilityDoesNotDependOnTau) {
  const FluidDomain duct = square_duct(16);
  const double k_ref = channel_k(duct, trt(1.0));
  for (double tau : {0.6, 0.8, 1.2, 1.5}) {
    const double k_trt = channel_k(duct, trt(tau)), k_bgk = channel_k(duct, bgk(tau));
    std::printf("[ duct ] L = 16, tau %.1f: TRT k/k(1) - 1 = %+.2e, BGK %+.2e\n", tau, k_trt / k_ref - 1, k_bgk / k_ref - 1);
    EXPECT_NEAR(k_trt, k_ref, 2e-8 * k_ref) << tau;
    if (tau == 0.6) EXPECT_NEAR(k_bgk / k_ref - 1, -0.0057, 0.0001);
    if (tau == 1.5) EXPECT_NEAR(k_bgk / k_ref - 1, 0.0253, 0.0001);
  }
}
