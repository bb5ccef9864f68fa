// Kozeny-Carman fit (src/upscale/kozeny_carman) on exact data, on data with a known residual
// structure, and the paper's k0 against the diameter it quotes.
#include <cmath>

#include <gtest/gtest.h>

#include "upscale/kozeny_carman.hpp"

namespace shearperm::upscale {
namespace {

TEST(KozenyCarman, ExactDataGiveTheirK0WithZeroWidthBounds) {
  const double k0 = 5e-9;
  std::vector<double> phi = {0.30, 0.33, 0.36, 0.40, 0.45}, k;
  for (double p : phi) k.push_back(k0 * p * p * p / ((1 - p) * (1 - p)));
  for (FitSpace space : {FitSpace::linear, FitSpace::log}) {
    const KozenyCarmanFit fit = fit_kozeny_carman(phi, k, space);
    EXPECT_NEAR(fit.k0 / k0, 1.0, 1e-12);
    EXPECT_NEAR(fit.r2, 1.0, 1e-12);
    EXPECT_LT(fit.ci95_high - fit.ci95_low, 1e-10 * k0);
    EXPECT_EQ(fit.n, 5u);
  }
}

TEST(KozenyCarman, TwoPointsByHand) {
  // f = (1, 2) (chosen porosities), k = (1.1, 1.9) k*: k0 = Σ f k / Σ f² = 4.9 / 5 k*; residuals
  // (0.12, -0.06) k*; s² = 0.018 k*²; SE = √(0.018 / 5) k*; t(0.975, 1) = 12.7062
  auto porosity_of = [](double f) {  // inverts f = φ³/(1-φ)² by bisection
    double lo = 1e-6, hi = 1 - 1e-6;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (kozeny_carman_factor(mid) < f ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  const double ks = 1e-10;
  const KozenyCarmanFit fit = fit_kozeny_carman({porosity_of(1.0), porosity_of(2.0)}, {1.1 * ks, 1.9 * ks});
  EXPECT_NEAR(fit.k0 / ks, 0.98, 1e-9);
  const double se = std::sqrt(0.018 / 5);
  EXPECT_NEAR(fit.standard_error / ks, se, 1e-8);
  EXPECT_NEAR((fit.ci95_high - fit.k0) / ks, 12.7062047 * se, 1e-6);
  // centred R²: SS_res = 0.018, SS_tot = 2 x 0.4² = 0.32
  EXPECT_NEAR(fit.r2, 1 - 0.018 / 0.32, 1e-8);
  EXPECT_NEAR(fit.r2_uncentred, 1 - 0.018 / (1.21 + 3.61), 1e-8);
}

TEST(KozenyCarman, ThePapersK0ImpliesItsGrainDiameter) {
  // k0 = 5,231 darcy -> d = √(180 k0) = 0.964 mm (the paper's Sect. 3.3)
  const double k0 = 5231 * 9.869233e-13;
  const double phi[2] = {0.3, 0.4};
  const KozenyCarmanFit fit = fit_kozeny_carman({phi[0], phi[1]}, {k0 * kozeny_carman_factor(phi[0]), k0 * kozeny_carman_factor(phi[1])});
  EXPECT_NEAR(fit.diameter, 0.964e-3, 0.0005e-3);
}

TEST(KozenyCarman, RefusesTooFewPointsAndImpossibleValues) {
  EXPECT_THROW(fit_kozeny_carman({0.3}, {1e-12}), std::invalid_argument);
  EXPECT_THROW(fit_kozeny_carman({0.3, 1.0}, {1e-12, 2e-12}), std::invalid_argument);
  EXPECT_THROW(fit_kozeny_carman({0.3, 0.4}, {1e-12, -2e-12}), std::invalid_argument);
  EXPECT_THROW(fit_kozeny_carman({0.3, 0.4}, {0.0, 2e-12}, FitSpace::log), std::invalid_argument);
  EXPECT_NO_THROW(fit_kozeny_carman({0.3, 0.4}, {0.0, 2e-12}));
  EXPECT_THROW(fit_kozeny_carman({0.3, 0.4}, {1e-12}), std::invalid_argument);
}

}  // namespace
}  // namespace shearperm::upscale
