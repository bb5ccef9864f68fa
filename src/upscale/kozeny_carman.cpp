#include "upscale/kozeny_carman.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <boost/math/distributions/students_t.hpp>

namespace shearperm::upscale {
namespace {

void check_points(const std::vector<double>& porosity, const std::vector<double>& k, FitSpace space) {
  if (porosity.size() != k.size()) throw std::invalid_argument("Kozeny-Carman fit: " + std::to_string(porosity.size()) + " porosities for " + std::to_string(k.size()) + " permeabilities");
  if (porosity.size() < 2) throw std::invalid_argument("Kozeny-Carman fit: " + std::to_string(porosity.size()) + " point(s); at least 2 are needed");
  for (std::size_t i = 0; i < k.size(); ++i) {
    if (!(porosity[i] > 0 && porosity[i] < 1)) throw std::invalid_argument("Kozeny-Carman fit: porosity " + std::to_string(porosity[i]) + " of point " + std::to_string(i + 1) + " is outside (0, 1)");
    if (!std::isfinite(k[i]) || k[i] < 0 || (space == FitSpace::log && k[i] == 0))
      throw std::invalid_argument("Kozeny-Carman fit: k = " + std::to_string(k[i]) + " of point " + std::to_string(i + 1) +
                                  (space == FitSpace::log ? " is not positive (a log-space fit needs k > 0)" : " is negative or not finite"));
  }
}

/// Two-sided 95% Student t quantile for `dof` degrees of freedom.
double t95(std::size_t dof) {
  return boost::math::quantile(boost::math::students_t_distribution<double>(static_cast<double>(dof)), 0.975);
}

struct Residuals {
  double ss_res = 0, ss_tot = 0, ss_raw = 0;
};

Residuals residuals(const std::vector<double>& y, const std::vector<double>& fitted) {
  Residuals r;
  double mean = 0;
  for (double v : y) mean += v / static_cast<double>(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) {
    r.ss_res += (y[i] - fitted[i]) * (y[i] - fitted[i]);
    r.ss_tot += (y[i] - mean) * (y[i] - mean);
    r.ss_raw += y[i] * y[i];
  }
  return r;
}

}  // namespace

double kozeny_carman_factor(double porosity) { return porosity * porosity * porosity / ((1 - porosity) * (1 - porosity)); }

KozenyCarmanFit fit_kozeny_carman(const std::vector<double>& porosity, const std::vector<double>& k, FitSpace space) {
  check_points(porosity, k, space);
  const std::size_t n = k.size();
  std::vector<double> f(n), y(n), fitted(n);
  for (std::size_t i = 0; i < n; ++i) f[i] = kozeny_carman_factor(porosity[i]);
  KozenyCarmanFit fit;
  fit.n = n;
  const double t = t95(n - 1);
  if (space == FitSpace::linear) {
    // one-parameter regression through the origin: k0 = Σ f k / Σ f², SE = s / √Σ f²,
    // s² = SS_res / (n - 1)
    double fk = 0, ff = 0;
    for (std::size_t i = 0; i < n; ++i) fk += f[i] * k[i], ff += f[i] * f[i];
    fit.k0 = fk / ff;
    for (std::size_t i = 0; i < n; ++i) y[i] = k[i], fitted[i] = fit.k0 * f[i];
    const Residuals r = residuals(y, fitted);
    fit.standard_error = std::sqrt(r.ss_res / static_cast<double>(n - 1) / ff);
    fit.ci95_low = fit.k0 - t * fit.standard_error, fit.ci95_high = fit.k0 + t * fit.standard_error;
    fit.r2 = r.ss_tot > 0 ? 1 - r.ss_res / r.ss_tot : 1.0;
    fit.r2_uncentred = 1 - r.ss_res / r.ss_raw;
  } else {
    // ln k = ln k0 + ln f: the intercept is the mean offset, SE(ln k0) = s / √n; the bounds are
    // symmetric in ln k0, so not about k0
    double offset = 0;
    for (std::size_t i = 0; i < n; ++i) offset += (std::log(k[i]) - std::log(f[i])) / static_cast<double>(n);
    fit.k0 = std::exp(offset);
    for (std::size_t i = 0; i < n; ++i) y[i] = std::log(k[i]), fitted[i] = offset + std::log(f[i]);
    const Residuals r = residuals(y, fitted);
    const double se_log = std::sqrt(r.ss_res / static_cast<double>(n - 1) / static_cast<double>(n));
    fit.standard_error = fit.k0 * se_log;
    fit.ci95_low = std::exp(offset - t * se_log), fit.ci95_high = std::exp(offset + t * se_log);
    fit.r2 = r.ss_tot > 0 ? 1 - r.ss_res / r.ss_tot : 1.0;
    fit.r2_uncentred = r.ss_raw > 0 ? 1 - r.ss_res / r.ss_raw : 1.0;
  }
  fit.diameter = std::sqrt(180.0 * fit.k0);
  return fit;
}

}  // namespace shearperm::upscale
