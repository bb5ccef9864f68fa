// Periodic simple cubic array of spheres against the Stokes drag of Zick & Homsy (1982, J. Fluid
// Mech. 115:13-26, Table 2): F = 6πμaKU per sphere with U the superficial velocity, so for one
// sphere of radius a in a periodic cell of side L the force balance G L³ = F gives
// k = μU/G = L³ / (6π a K). TRT (Λ = 3/16) with half-way bounce-back on the staircase sphere.
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "lbm/permeability.hpp"

using namespace shearperm::lbm;

namespace {
constexpr double kPhi = 0.216, kK = 7.442;  // Zick & Homsy, simple cubic, φ = 0.216

/// Relative error of k for a sphere of about `diameter` lattice nodes.
double sphere_array_error(int diameter) {
  // cell side L and radius a with a = L (3φ / 4π)^(1/3): the nominal solid fraction is exact
  const auto L = static_cast<std::int64_t>(std::lround(diameter / (2.0 * std::cbrt(3.0 * kPhi / (4.0 * std::numbers::pi)))));
  const double a = static_cast<double>(L) * std::cbrt(3.0 * kPhi / (4.0 * std::numbers::pi));
  PermeabilityRequest r;
  r.n = {L, L, L};
  r.solid.assign(static_cast<std::size_t>(L * L * L), 0);
  const double c = 0.5 * static_cast<double>(L);
  for (std::int64_t k = 0; k < L; ++k)
    for (std::int64_t j = 0; j < L; ++j)
      for (std::int64_t i = 0; i < L; ++i) {
        const double x = i + 0.5 - c, y = j + 0.5 - c, z = k + 0.5 - c;
        if (x * x + y * y + z * z <= a * a) r.solid[static_cast<std::size_t>(i + L * (j + L * k))] = 255;
      }
  r.boundary = Boundary::periodic;
  r.tau = 1.5;  // TRT's k does not depend on τ; a larger ν converges in fewer steps
  r.tolerance = 1e-8;
  r.max_steps = 200000;
  const PermeabilityResult res = compute_permeability(r);
  EXPECT_TRUE(res.converged);
  const double exact = static_cast<double>(L * L * L) / (6.0 * std::numbers::pi * a * kK);
  const double error = res.k_lattice / exact - 1;
  std::printf("[ sphere array ] D = %5.1f nodes (cell %ld³): k / k_Zick-Homsy - 1 = %+.4f (%ld steps, %.0f MFLUPS)\n", 2 * a,
              static_cast<long>(L), error, res.steps, res.mflups);
  return error;
}
}  // namespace

TEST(SphereArray, ErrorFallsFrom16To32NodesPerDiameter) {
  // the README's −2.9% and −1.0%, each at its own resolution to the digits stated
  const double e16 = sphere_array_error(16), e32 = sphere_array_error(32);
  EXPECT_NEAR(e16, -0.029, 0.0005);
  EXPECT_NEAR(e32, -0.010, 0.0005);
  EXPECT_LT(std::abs(e32), std::abs(e16));
}

// ctest label `slow`: 64 nodes per diameter, the 2% criterion.
TEST(SphereArraySlow, WithinTwoPercentAt64NodesPerDiameter) {
  EXPECT_LT(std::abs(sphere_array_error(64)), 0.02);
}
