#pragma once
// Grain size distributions. The paper's sand (Fig. 1): D50 = 1.00 mm by volume, D10 = 0.754 mm,
// Cu = D60/D10 = 1.4, read as log-normal by volume: ln d ~ N(ln D50, σ²) with σ = ln(D50/D10)/z90
// (z90 = 1.2816, the standard normal's 90% point), σ = 0.2204, which gives Cu = e^{σ(z60 + z90)} = 1.40.
// Sampling draws by number: a log-normal by volume with median D50 is log-normal by number with
// median D50·e^{-3σ²} (the Hatch-Choate relation), truncated at ±2.5σ. Or a sieve curve
// (GradationCurve), log-linear between its points.
#include <optional>
#include <random>
#include <vector>

namespace shearperm {

struct LogNormalPsd {
  double d50 = 1e-3;      // median diameter by volume, m
  double sigma_ln = 0.22;  // standard deviation of ln d
  double truncate = 2.5;   // samples beyond d50·e^{±truncate·σ} are redrawn

  /// The PSD with the given D50 and D10 (by volume). Throws std::invalid_argument unless 0 < d10 < d50.
  static LogNormalPsd from_d10(double d50, double d10);
  /// The diameter below which fraction p of the volume lies (untruncated), 0 < p < 1.
  double quantile_by_volume(double p) const;
};

/// A sieve curve, as laboratories report a PSD: the percent passing by volume (mass, at one grain
/// density) at each diameter, linear in ln d between the points (the semi-log plot's straight
/// segments). Within a segment [a, b] of ln d the volume density is uniform in ln d, so the number
/// density is ∝ d^-3 there, and both its CDF and its inverse are closed forms (draw_by_number).
class GradationCurve {
public:
  struct Point {
    double d = 0;        // m
    double passing = 0;  // percent by volume, 0..100
  };
  /// Throws std::invalid_argument naming the offending point (0-based) unless: at least 2 points,
  /// diameters > 0 and strictly increasing, passing non-decreasing, the first 0 and the last 100.
  explicit GradationCurve(std::vector<Point> points);

  const std::vector<Point>& points() const { return points_; }
  double d_min() const { return points_.front().d; }
  double d_max() const { return points_.back().d; }
  /// Fraction (0..1) of the volume in grains smaller than d.
  double passing_by_volume(double d) const;
  /// The diameter below which fraction p of the volume lies, 0 <= p <= 1.
  double quantile_by_volume(double p) const;
  /// One diameter drawn by number (the exact inverse of the number CDF).
  double draw_by_number(std::mt19937_64& rng) const;
  /// The volume-weighted mean of d^k, E_V[d^k] (closed form per segment).
  double volume_moment(double k) const;

private:
  std::vector<Point> points_;
  std::vector<double> number_cdf_;  // at each point, of the number distribution
};

/// The grains' size distribution of a scene: the D10/D50 log-normal or a sieve curve.
class GrainSizeDistribution {
public:
  GrainSizeDistribution(LogNormalPsd log_normal = {}) : log_normal_(log_normal) {}  // NOLINT: implicit
  GrainSizeDistribution(GradationCurve curve) : curve_(std::move(curve)) {}         // NOLINT: implicit
  bool is_curve() const { return curve_.has_value(); }
  const LogNormalPsd& log_normal() const { return log_normal_; }
  const GradationCurve& curve() const { return *curve_; }
  /// The median by volume (the log-normal's d50 exactly).
  double d50() const { return curve_ ? curve_->quantile_by_volume(0.5) : log_normal_.d50; }
  double quantile_by_volume(double p) const { return curve_ ? curve_->quantile_by_volume(p) : log_normal_.quantile_by_volume(p); }

private:
  LogNormalPsd log_normal_;
  std::optional<GradationCurve> curve_;
};

/// What a laboratory reports of a gradation: D10, D30, D50, D60, Cu = D60/D10, Cc = D30²/(D10 D60),
/// the smallest and largest diameter, the mean grain volume (by number) and the Sauter diameter
/// D32 = Σd³/Σd² (m, m³).
struct GradationSummary {
  double d10 = 0, d30 = 0, d50 = 0, d60 = 0, cu = 0, cc = 0, d_min = 0, d_max = 0, mean_grain_volume = 0, sauter_diameter = 0;
};
/// Of the distribution: the mean grain volume is (π/6) / E_V[d^-3] and D32 = 1 / E_V[d^-1] (number
/// and volume weights differ by d³). The log-normal's over its truncated range; its quantiles are
/// the untruncated closed forms.
GradationSummary summarize(const GrainSizeDistribution& psd);
/// Of a sample of diameters (quantiles by volume, sample_quantile_by_volume).
GradationSummary summarize_sample(const std::vector<double>& diameters);

/// Diameters drawn until their volume reaches `solid_volume` (the last one kept when that brings the
/// total closer to the target). Deterministic for a given generator state.
std::vector<double> sample_diameters(const LogNormalPsd& psd, double solid_volume, std::mt19937_64& rng);
std::vector<double> sample_diameters(const GrainSizeDistribution& psd, double solid_volume, std::mt19937_64& rng);

/// The diameter below which fraction p of the sample's volume lies (linear in the cumulative volume).
double sample_quantile_by_volume(std::vector<double> diameters, double p);

}  // namespace shearperm
