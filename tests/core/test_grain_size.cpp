// The paper's PSD (Fig. 1): D50 = 1.00 mm by volume, D10 = 0.754 mm, Cu = D60/D10 = 1.4; both the
// closed-form quantiles of the log-normal and those of a large sample drawn by number.
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "core/grain_size.hpp"

using namespace shearperm;

TEST(GrainSize, PaperPsdFromD50AndD10HasTheirQuantilesAndCu) {
  const LogNormalPsd psd = LogNormalPsd::from_d10(1.00e-3, 0.754e-3);
  EXPECT_NEAR(psd.sigma_ln, 0.2204, 1e-4);
  EXPECT_NEAR(psd.quantile_by_volume(0.5), 1.00e-3, 1e-12);
  EXPECT_NEAR(psd.quantile_by_volume(0.1), 0.754e-3, 1e-12);
  EXPECT_NEAR(psd.quantile_by_volume(0.6) / psd.quantile_by_volume(0.1), 1.40, 0.01);
  EXPECT_THROW(LogNormalPsd::from_d10(1e-3, 2e-3), std::invalid_argument);
}

TEST(GrainSize, SampleDrawnByNumberHasTheVolumeQuantiles) {
  // drawing by number with the Hatch-Choate median must give the by-volume quantiles; truncation at
  // ±2.5σ moves D10 and D60 by well under 1%
  const LogNormalPsd psd = LogNormalPsd::from_d10(1.00e-3, 0.754e-3);
  std::mt19937_64 rng(42);
  const std::vector<double> d = sample_diameters(psd, 2e-5, rng);  // 20 cm³ of grains: ~38,000 of them
  ASSERT_GT(d.size(), 20000u);
  EXPECT_NEAR(sample_quantile_by_volume(d, 0.5) / 1.00e-3, 1, 0.01);
  EXPECT_NEAR(sample_quantile_by_volume(d, 0.1) / 0.754e-3, 1, 0.01);
  EXPECT_NEAR(sample_quantile_by_volume(d, 0.6) / sample_quantile_by_volume(d, 0.1), 1.40, 0.02);
  double volume = 0;
  for (double x : d) volume += 3.14159265358979 / 6 * x * x * x;
  EXPECT_NEAR(volume / 2e-5, 1, 2e-3);  // the last grain brings the total closest to the target
}

namespace {

/// The curve's percent passing at d by its definition, straight lines in ln d between the points
/// (the test's own reading of the input, not GradationCurve's).
double passing_of(const std::vector<GradationCurve::Point>& pts, double d) {
  if (d <= pts.front().d) return 0;
  for (std::size_t i = 1; i < pts.size(); ++i)
    if (d <= pts[i].d) return (pts[i - 1].passing + (pts[i].passing - pts[i - 1].passing) * std::log(d / pts[i - 1].d) / std::log(pts[i].d / pts[i - 1].d)) / 100;
  return 1;
}

// a sand's sieve curve with a fine and a coarse tail (the shape of the paper's Fig. 1 sand, D50 1 mm)
const std::vector<GradationCurve::Point> kSand = {{0.45e-3, 0}, {0.6e-3, 3}, {0.75e-3, 10}, {0.9e-3, 30}, {1.0e-3, 50}, {1.1e-3, 62}, {1.4e-3, 92}, {2.0e-3, 100}};

}  // namespace

// Kolmogorov-Smirnov on 10^5 draws: the grains drawn by number, weighted by their volume, follow
// the curve's percent passing. The weighted empirical CDF has an effective sample size
// n_eff = (Σw)²/Σw², and at the 0.1% level the KS distance stays under 1.95/√n_eff.
TEST(GrainSize, GradationDrawsFollowTheSieveCurveByVolume) {
  const GradationCurve curve(kSand);
  std::mt19937_64 rng(7);
  std::vector<double> d(100000);
  for (double& x : d) x = curve.draw_by_number(rng);
  std::sort(d.begin(), d.end());
  double total = 0, total_sq = 0;
  for (double x : d) total += x * x * x, total_sq += x * x * x * x * x * x;
  const double n_eff = total * total / total_sq;
  double below = 0, ks = 0;
  for (double x : d) {
    const double expected = passing_of(kSand, x);
    ks = std::max(ks, std::abs(below / total - expected));
    below += x * x * x;
    ks = std::max(ks, std::abs(below / total - expected));
  }
  std::printf("[ gradation ] KS distance %.4f, n_eff %.0f, 0.1%% bound %.4f\n", ks, n_eff, 1.95 / std::sqrt(n_eff));
  EXPECT_LT(ks, 1.95 / std::sqrt(n_eff));
  EXPECT_GE(d.front(), kSand.front().d);
  EXPECT_LE(d.back(), kSand.back().d);
  for (double p : {0.1, 0.3, 0.5, 0.6}) EXPECT_NEAR(passing_of(kSand, curve.quantile_by_volume(p)), p, 1e-12) << p;
  EXPECT_NEAR(curve.quantile_by_volume(0.5), 1.0e-3, 1e-15);
  EXPECT_NEAR(curve.quantile_by_volume(0.1), 0.75e-3, 1e-15);
}

// A curve straight from d_a to d_b (volume uniform in ln d) has closed forms: D_p = d_a r^p with
// r = d_b/d_a, so Cu = r^0.5 and Cc = r^-0.1; E_V[d^k] = (d_b^k - d_a^k)/(k ln r), so the mean
// grain volume by number is (π/6)·3 ln r/(d_a^-3 - d_b^-3) and D32 = ln r/(1/d_a - 1/d_b). A large
// sample's summary agrees with them.
TEST(GrainSize, SummaryOfAStraightCurveHasItsClosedForms) {
  const double a = 0.6e-3, b = 1.5e-3, r = b / a, pi = 3.14159265358979323846;
  const GrainSizeDistribution psd(GradationCurve({{a, 0}, {b, 100}}));
  const GradationSummary s = summarize(psd);
  EXPECT_NEAR(s.d10, a * std::pow(r, 0.1), 1e-15);
  EXPECT_NEAR(s.d30, a * std::pow(r, 0.3), 1e-15);
  EXPECT_NEAR(s.d50, a * std::pow(r, 0.5), 1e-15);
  EXPECT_NEAR(s.cu, std::pow(r, 0.5), 1e-12);
  EXPECT_NEAR(s.cc, std::pow(r, -0.1), 1e-12);
  EXPECT_EQ(s.d_min, a);
  EXPECT_EQ(s.d_max, b);
  const double mean_volume = pi / 6 * 3 * std::log(r) / (std::pow(a, -3) - std::pow(b, -3));
  const double sauter = std::log(r) / (1 / a - 1 / b);
  EXPECT_NEAR(s.mean_grain_volume / mean_volume, 1, 1e-12);
  EXPECT_NEAR(s.sauter_diameter / sauter, 1, 1e-12);
  std::mt19937_64 rng(3);
  const GradationSummary m = summarize_sample(sample_diameters(psd, 3e-5, rng));  // ~60,000 grains
  EXPECT_NEAR(m.mean_grain_volume / mean_volume, 1, 0.01);
  EXPECT_NEAR(m.sauter_diameter / sauter, 1, 0.005);
  EXPECT_NEAR(m.d50 / s.d50, 1, 0.01);
  EXPECT_NEAR(m.cu / s.cu, 1, 0.02);
}

// The log-normal keeps its draws (the same sequence as before the curves existed) and its summary
// agrees with a large sample of it.
TEST(GrainSize, LogNormalSummaryAgreesWithItsSample) {
  const LogNormalPsd psd = LogNormalPsd::from_d10(1.00e-3, 0.754e-3);
  std::mt19937_64 a(42), b(42);
  EXPECT_EQ(sample_diameters(psd, 1e-6, a), sample_diameters(GrainSizeDistribution(psd), 1e-6, b));
  EXPECT_EQ(GrainSizeDistribution(psd).d50(), psd.d50);
  const GradationSummary s = summarize(psd);
  std::mt19937_64 rng(5);
  const GradationSummary m = summarize_sample(sample_diameters(psd, 2e-5, rng));
  EXPECT_NEAR(s.cu, 1.40, 0.01);
  EXPECT_NEAR(m.mean_grain_volume / s.mean_grain_volume, 1, 0.01);
  EXPECT_NEAR(m.sauter_diameter / s.sauter_diameter, 1, 0.005);
  EXPECT_GE(m.d_min, s.d_min);
  EXPECT_LE(m.d_max, s.d_max);
}

TEST(GrainSize, ImpossibleCurvesAreRefusedNamingThePoint) {
  using P = std::vector<GradationCurve::Point>;
  const auto message = [](const P& p) {
    try {
      GradationCurve c(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message({{1e-3, 0}}), "a gradation curve needs at least 2 points [d, percent passing]");
  EXPECT_NE(message({{1e-3, 0}, {0.9e-3, 100}}).find("point 1: the diameters must increase"), std::string::npos);
  EXPECT_NE(message({{0.5e-3, 0}, {1e-3, 60}, {1.2e-3, 50}, {2e-3, 100}}).find("point 2: the percent passing must not decrease"), std::string::npos);
  EXPECT_NE(message({{0.5e-3, 1}, {2e-3, 100}}).find("point 0"), std::string::npos);
  EXPECT_NE(message({{0.5e-3, 0}, {2e-3, 99}}).find("point 1"), std::string::npos);
  EXPECT_NE(message({{-0.5e-3, 0}, {2e-3, 100}}).find("positive"), std::string::npos);
  EXPECT_NE(message({{0.5e-3, 0}, {2e-3, 101}}).find("[0, 100]"), std::string::npos);
  EXPECT_EQ(message(kSand), "accepted");
}
