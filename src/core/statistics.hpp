#pragma once
// Small-sample statistics for seed ensembles: Student's t distribution (its CDF through the
// regularized incomplete beta function, I_x(a, b), by its continued fraction; Abramowitz & Stegun
// 26.5.8 and 26.7.1) and the summary of a sample with its 95% confidence interval of the mean.
#include <vector>

namespace shearperm {

/// I_x(a, b), 0 <= x <= 1, a, b > 0. Throws std::invalid_argument outside that domain.
double regularized_incomplete_beta(double x, double a, double b);

/// P(T <= t) for Student's t with `dof` > 0 degrees of freedom.
double student_t_cdf(double t, double dof);

/// The t with P(T <= t) = p, 0 < p < 1 (bisection on the CDF to 1e-12 relative).
double student_t_quantile(double p, double dof);

struct SampleSummary {
  int n = 0;
  double mean = 0, std = 0;           // std: the sample standard deviation (n - 1 in the denominator); 0 for n = 1
  double ci95_low = 0, ci95_high = 0;  // mean ± t(0.975, n - 1) std / √n; the mean itself for n = 1
  double min = 0, max = 0;
};
/// Throws std::invalid_argument for an empty sample.
SampleSummary sample_summary(const std::vector<double>& values);

}  // namespace shearperm
