#include "core/grain_size.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace shearperm {
namespace {

/// Inverse of the standard normal CDF by bisection on erfc (exact to 1e-12, no table).
double normal_quantile(double p) {
  if (!(p > 0 && p < 1)) throw std::invalid_argument("quantile level must be in (0, 1)");
  double lo = -10, hi = 10;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::numbers::sqrt2) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

LogNormalPsd LogNormalPsd::from_d10(double d50, double d10) {
  if (!(d10 > 0 && d10 < d50)) throw std::invalid_argument("the PSD needs 0 < D10 < D50");
  LogNormalPsd p;
  p.d50 = d50;
  p.sigma_ln = std::log(d50 / d10) / -normal_quantile(0.1);
  return p;
}

double LogNormalPsd::quantile_by_volume(double p) const { return d50 * std::exp(sigma_ln * normal_quantile(p)); }

namespace {

/// Diameters from `draw` (0 for a rejected draw) until their volume reaches `solid_volume`.
template <class Draw>
std::vector<double> fill_volume(double solid_volume, Draw&& draw) {
  std::vector<double> d;
  double volume = 0;
  while (volume < solid_volume) {
    const double di = draw();
    if (di == 0) continue;
    const double vi = std::numbers::pi / 6.0 * di * di * di;
    if (volume + vi > solid_volume && volume + 0.5 * vi <= solid_volume) {
      d.push_back(di);  // the closest count to the target
      break;
    }
    if (volume + vi > solid_volume) break;
    d.push_back(di);
    volume += vi;
  }
  return d;
}

}  // namespace

std::vector<double> sample_diameters(const LogNormalPsd& psd, double solid_volume, std::mt19937_64& rng) {
  const double s = psd.sigma_ln;
  std::lognormal_distribution<double> by_number(std::log(psd.d50) - 3.0 * s * s, s);
  const double d_min = psd.d50 * std::exp(-psd.truncate * s), d_max = psd.d50 * std::exp(psd.truncate * s);
  return fill_volume(solid_volume, [&] {
    const double di = by_number(rng);
    return di < d_min || di > d_max ? 0.0 : di;
  });
}

std::vector<double> sample_diameters(const GrainSizeDistribution& psd, double solid_volume, std::mt19937_64& rng) {
  if (!psd.is_curve()) return sample_diameters(psd.log_normal(), solid_volume, rng);
  return fill_volume(solid_volume, [&] { return psd.curve().draw_by_number(rng); });
}

GradationCurve::GradationCurve(std::vector<Point> points) : points_(std::move(points)) {
  const auto bad = [](std::size_t i, const std::string& what) { throw std::invalid_argument("point " + std::to_string(i) + ": " + what); };
  if (points_.size() < 2) throw std::invalid_argument("a gradation curve needs at least 2 points [d, percent passing]");
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const Point& q = points_[i];
    if (!(q.d > 0) || !std::isfinite(q.d)) bad(i, "the diameter must be a positive number of metres");
    if (!(q.passing >= 0 && q.passing <= 100)) bad(i, "the percent passing must be in [0, 100]");
    if (i > 0 && !(q.d > points_[i - 1].d)) bad(i, "the diameters must increase from point to point");
    if (i > 0 && q.passing < points_[i - 1].passing) bad(i, "the percent passing must not decrease as the diameter grows");
  }
  if (points_.front().passing != 0) bad(0, "the curve must start at 0% passing (the smallest grain)");
  if (points_.back().passing != 100) bad(points_.size() - 1, "the curve must end at 100% passing (the largest grain)");
  // number CDF: in segment i, volume density c = ΔP/Δu uniform in u = ln d, number ∝ c e^{-3u}
  number_cdf_.assign(points_.size(), 0.0);
  for (std::size_t i = 1; i < points_.size(); ++i) {
    const double a = std::log(points_[i - 1].d), b = std::log(points_[i].d);
    const double c = (points_[i].passing - points_[i - 1].passing) / (b - a);
    number_cdf_[i] = number_cdf_[i - 1] + c * (std::exp(-3 * a) - std::exp(-3 * b)) / 3;
  }
  for (double& f : number_cdf_) f /= number_cdf_.back();
}

double GradationCurve::passing_by_volume(double d) const {
  if (d <= d_min()) return 0;
  if (d >= d_max()) return 1;
  std::size_t i = 1;
  while (points_[i].d < d) ++i;
  const Point &lo = points_[i - 1], &hi = points_[i];
  return (lo.passing + (hi.passing - lo.passing) * std::log(d / lo.d) / std::log(hi.d / lo.d)) / 100;
}

double GradationCurve::quantile_by_volume(double p) const {
  if (!(p >= 0 && p <= 1)) throw std::invalid_argument("quantile level must be in [0, 1]");
  const double target = 100 * p;
  std::size_t i = 1;
  while (i + 1 < points_.size() && points_[i].passing < target) ++i;
  const Point &lo = points_[i - 1], &hi = points_[i];
  if (hi.passing == lo.passing) return lo.d;
  return lo.d * std::exp(std::log(hi.d / lo.d) * (target - lo.passing) / (hi.passing - lo.passing));
}

double GradationCurve::draw_by_number(std::mt19937_64& rng) const {
  const double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  std::size_t i = 1;
  while (i + 1 < points_.size() && number_cdf_[i] < u) ++i;
  const double a = std::log(points_[i - 1].d), b = std::log(points_[i].d);
  const double span = number_cdf_[i] - number_cdf_[i - 1];
  if (span <= 0) return points_[i - 1].d;  // a flat segment holds no grains
  // inverse of ∫_a^x e^{-3u} du / ∫_a^b e^{-3u} du = t
  const double t = (u - number_cdf_[i - 1]) / span;
  const double ea = std::exp(-3 * a), eb = std::exp(-3 * b);
  return std::exp(-std::log(ea - t * (ea - eb)) / 3);
}

double GradationCurve::volume_moment(double k) const {
  double m = 0;
  for (std::size_t i = 1; i < points_.size(); ++i) {
    const double a = std::log(points_[i - 1].d), b = std::log(points_[i].d);
    const double w = (points_[i].passing - points_[i - 1].passing) / 100;  // the segment's volume fraction
    m += w * (k == 0 ? 1.0 : (std::exp(k * b) - std::exp(k * a)) / (k * (b - a)));
  }
  return m;
}

namespace {

/// E_V[d^k] of the log-normal by volume truncated to [d50 e^{-tσ}, d50 e^{tσ}], by Simpson's rule in
/// ln d (2,000 intervals: the integrand is smooth).
double log_normal_volume_moment(const LogNormalPsd& p, double k) {
  const int n = 2000;
  const double lo = -p.truncate * p.sigma_ln, h = 2 * p.truncate * p.sigma_ln / n;
  double num = 0, den = 0;
  for (int i = 0; i <= n; ++i) {
    const double x = lo + i * h;  // ln(d / d50)
    const double w = (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2)) * std::exp(-0.5 * x * x / (p.sigma_ln * p.sigma_ln));
    num += w * std::pow(p.d50 * std::exp(x), k);
    den += w;
  }
  return num / den;
}

GradationSummary with_ratios(GradationSummary s) {
  s.cu = s.d60 / s.d10;
  s.cc = s.d30 * s.d30 / (s.d10 * s.d60);
  return s;
}

}  // namespace

GradationSummary summarize(const GrainSizeDistribution& psd) {
  GradationSummary s;
  s.d10 = psd.quantile_by_volume(0.1), s.d30 = psd.quantile_by_volume(0.3), s.d50 = psd.d50(), s.d60 = psd.quantile_by_volume(0.6);
  const auto moment = [&](double k) { return psd.is_curve() ? psd.curve().volume_moment(k) : log_normal_volume_moment(psd.log_normal(), k); };
  if (psd.is_curve()) {
    s.d_min = psd.curve().d_min(), s.d_max = psd.curve().d_max();
  } else {
    const LogNormalPsd& p = psd.log_normal();
    s.d_min = p.d50 * std::exp(-p.truncate * p.sigma_ln), s.d_max = p.d50 * std::exp(p.truncate * p.sigma_ln);
  }
  s.mean_grain_volume = std::numbers::pi / 6 / moment(-3);
  s.sauter_diameter = 1 / moment(-1);
  return with_ratios(s);
}

GradationSummary summarize_sample(const std::vector<double>& diameters) {
  if (diameters.empty()) throw std::invalid_argument("no diameters");
  GradationSummary s;
  s.d10 = sample_quantile_by_volume(diameters, 0.1), s.d30 = sample_quantile_by_volume(diameters, 0.3);
  s.d50 = sample_quantile_by_volume(diameters, 0.5), s.d60 = sample_quantile_by_volume(diameters, 0.6);
  double d2 = 0, d3 = 0;
  s.d_min = diameters.front(), s.d_max = diameters.front();
  for (double d : diameters) d2 += d * d, d3 += d * d * d, s.d_min = std::min(s.d_min, d), s.d_max = std::max(s.d_max, d);
  s.mean_grain_volume = std::numbers::pi / 6 * d3 / static_cast<double>(diameters.size());
  s.sauter_diameter = d3 / d2;
  return with_ratios(s);
}

double sample_quantile_by_volume(std::vector<double> diameters, double p) {
  if (diameters.empty()) throw std::invalid_argument("no diameters");
  std::sort(diameters.begin(), diameters.end());
  double total = 0;
  for (double d : diameters) total += d * d * d;
  double below = 0;
  for (std::size_t k = 0; k < diameters.size(); ++k) {
    const double v = diameters[k] * diameters[k] * diameters[k];
    if (below + v >= p * total) {
      if (k == 0) return diameters[0];
      const double t = (p * total - below) / v;  // interpolate inside this grain's share
      return diameters[k - 1] + t * (diameters[k] - diameters[k - 1]);
    }
    below += v;
  }
  return diameters.back();
}

}  // namespace shearperm
