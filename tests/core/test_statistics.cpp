// Student's t against its closed forms: one degree of freedom is the Cauchy distribution
// (t_p = tan(π(p - 1/2))), two have t_p = (2p - 1) √(2 / (1 - (2p - 1)²)), and many tend to the
// normal; the incomplete beta against I_x(a, 1) = x^a and I_x(1, b) = 1 - (1 - x)^b.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/statistics.hpp"

using namespace shearperm;

TEST(Statistics, IncompleteBetaHasItsClosedForms) {
  for (double x : {0.01, 0.3, 0.5, 0.9, 0.999}) {
    EXPECT_NEAR(regularized_incomplete_beta(x, 2.5, 1.0), std::pow(x, 2.5), 1e-13) << x;
    EXPECT_NEAR(regularized_incomplete_beta(x, 1.0, 3.5), 1 - std::pow(1 - x, 3.5), 1e-13) << x;
    EXPECT_NEAR(regularized_incomplete_beta(x, 2.0, 7.0) + regularized_incomplete_beta(1 - x, 7.0, 2.0), 1.0, 1e-13) << x;
  }
  EXPECT_THROW(regularized_incomplete_beta(1.5, 1, 1), std::invalid_argument);
}

TEST(Statistics, StudentTQuantilesHaveTheirClosedForms) {
  for (double p : {0.6, 0.9, 0.975, 0.995}) {
    EXPECT_NEAR(student_t_quantile(p, 1), std::tan(std::numbers::pi * (p - 0.5)), 1e-9 * std::tan(std::numbers::pi * (p - 0.5))) << p;
    const double q = 2 * p - 1;
    EXPECT_NEAR(student_t_quantile(p, 2), q * std::sqrt(2 / (1 - q * q)), 1e-10) << p;
    EXPECT_NEAR(student_t_quantile(1 - p, 2), -q * std::sqrt(2 / (1 - q * q)), 1e-10) << p;
  }
  EXPECT_NEAR(student_t_quantile(0.975, 1e7), 1.959963984540054, 1e-6);  // the normal's 97.5% point
  EXPECT_NEAR(student_t_cdf(0, 5), 0.5, 1e-15);
}

TEST(Statistics, SampleSummaryAndItsInterval) {
  const SampleSummary s = sample_summary({1.0, 2.0, 4.0});
  EXPECT_DOUBLE_EQ(s.mean, 7.0 / 3);
  EXPECT_NEAR(s.std, std::sqrt((16.0 / 9 + 1.0 / 9 + 25.0 / 9) / 2), 1e-15);
  const double q = 0.95;  // t(0.975, 2) in closed form
  EXPECT_NEAR(s.ci95_high - s.mean, q * std::sqrt(2 / (1 - q * q)) * s.std / std::sqrt(3.0), 1e-9);
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 4.0);
  const SampleSummary one = sample_summary({5.0});
  EXPECT_EQ(one.std, 0.0);
  EXPECT_EQ(one.ci95_low, 5.0);
  EXPECT_THROW(sample_summary({}), std::invalid_argument);
}
