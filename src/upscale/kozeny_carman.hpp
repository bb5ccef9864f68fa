#pragma once
// The Kozeny-Carman relation k = k0 φ³ / (1 - φ)² (the paper's Eq. 15) fitted through the cells'
// porosity and permeability, with the grain diameter it implies (k0 = d² / 180, Carman 1937).
#include <vector>

namespace shearperm::upscale {

enum class FitSpace {
  linear,  // least squares of k - k0 f(φ): k0 = Σ f k / Σ f²
  log      // least squares of ln k - ln k0 - ln f(φ): ln k0 = mean(ln k - ln f)
};

struct KozenyCarmanFit {
  double k0 = 0;              // m²
  double standard_error = 0;  // of k0, m² (linear); of ln k0 mapped to k0 (log: k0 × SE(ln k0))
  double ci95_low = 0, ci95_high = 0;  // 95% bounds on k0, Student t with n - 1 degrees of freedom
  double r2 = 0;              // centred: 1 - SS_res / Σ (y - ȳ)², y = k (linear) or ln k (log)
  double r2_uncentred = 0;    // 1 - SS_res / Σ y² (the usual definition for a fit through the origin)
  double diameter = 0;        // √(180 k0), m
  std::size_t n = 0;
};

/// f(φ) = φ³ / (1 - φ)².
double kozeny_carman_factor(double porosity);

/// Fits k0 through (porosity[i], k[i]). Throws std::invalid_argument for fewer than 2 points,
/// lengths that differ, a porosity outside (0, 1), or a k that is not positive in log space (not
/// finite or negative in linear space).
KozenyCarmanFit fit_kozeny_carman(const std::vector<double>& porosity, const std::vector<double>& k, FitSpace space = FitSpace::linear);

}  // namespace shearperm::upscale
