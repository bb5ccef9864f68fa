#include "core/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace shearperm {
namespace {

/// The continued fraction of I_x(a, b) (A&S 26.5.8), evaluated by the modified Lentz method;
/// converges fast for x < (a + 1) / (a + b + 2).
double beta_fraction(double x, double a, double b) {
  constexpr double tiny = 1e-300, eps = 1e-15;
  double c = 1, d = 1 - (a + b) * x / (a + 1);
  d = 1 / (std::abs(d) < tiny ? tiny : d);
  double f = d;
  for (int m = 1; m < 1000; ++m) {
    for (int half = 0; half < 2; ++half) {
      // the even term d_{2m} = m (b - m) x / ((a + 2m - 1)(a + 2m)), the odd d_{2m+1} = -(a + m)(a + b + m) x / ((a + 2m)(a + 2m + 1))
      const double num = half == 0 ? m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m)) : -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1));
      d = 1 + num * d;
      d = 1 / (std::abs(d) < tiny ? tiny : d);
      c = 1 + num / c;
      if (std::abs(c) < tiny) c = tiny;
      const double step = c * d;
      f *= step;
      if (half == 1 && std::abs(step - 1) < eps) return f;
    }
  }
  return f;
}

}  // namespace

double regularized_incomplete_beta(double x, double a, double b) {
  if (!(a > 0 && b > 0 && x >= 0 && x <= 1)) throw std::invalid_argument("incomplete beta: need 0 <= x <= 1 and a, b > 0");
  if (x == 0 || x == 1) return x;
  // x^a (1-x)^b / (a B(a, b)) times the fraction; the symmetry I_x(a,b) = 1 - I_{1-x}(b,a) where it converges slowly
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1) / (a + b + 2)) return front * beta_fraction(x, a, b) / a;
  return 1 - front * beta_fraction(1 - x, b, a) / b;
}

double student_t_cdf(double t, double dof) {
  if (!(dof > 0)) throw std::invalid_argument("Student's t: the degrees of freedom must be positive");
  const double tail = 0.5 * regularized_incomplete_beta(dof / (dof + t * t), 0.5 * dof, 0.5);  // P(T > |t|)
  return t >= 0 ? 1 - tail : tail;
}

double student_t_quantile(double p, double dof) {
  if (!(p > 0 && p < 1)) throw std::invalid_argument("Student's t quantile: p must be in (0, 1)");
  if (p < 0.5) return -student_t_quantile(1 - p, dof);
  double lo = 0, hi = 1;
  while (student_t_cdf(hi, dof) < p) hi *= 2;
  for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (student_t_cdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

SampleSummary sample_summary(const std::vector<double>& v) {
  if (v.empty()) throw std::invalid_argument("an empty sample has no summary");
  SampleSummary s;
  s.n = static_cast<int>(v.size());
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / s.n;
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = s.n > 1 ? std::sqrt(ss / (s.n - 1)) : 0.0;
  const double half = s.n > 1 ? student_t_quantile(0.975, s.n - 1) * s.std / std::sqrt(static_cast<double>(s.n)) : 0.0;
  s.ci95_low = s.mean - half, s.ci95_high = s.mean + half;
  s.min = *std::min_element(v.begin(), v.end()), s.max = *std::max_element(v.begin(), v.end());
  return s;
}

}  // namespace shearperm
