#pragma once
// Acceleration of the approach to steady state by extrapolating along its slowest mode.
//
// Late in a permeability solve the state decays to its fixed point as one exponential: on the 80³
// DEM-like cell the mean velocity's change between checks falls by the same factor r = 0.794 per
// 100 steps from step ~1,000 to 6,400 (the pressure field diffusing through the pores, time
// constant L²/(π² c_s² k / (ν φ)) ≈ 430 steps). When the changes Δ_n = x_n - x_{n-1} of a state
// sequence shrink geometrically, x_n + Σ_{k≥1} r^k Δ_n = x_n + r/(1 - r) Δ_n is its limit (Aitken's
// Δ² process applied to the whole state, the idea of vector extrapolation, Sidi 2017, "Vector
// Extrapolation Methods with Applications", SIAM, ch. 1). The jump removes the dominant mode; the
// faster ones left decay on their own. The fixed point, and so the converged k, is that of the
// lattice Boltzmann update itself: the jump only changes where the iteration stands.
// The solver (flow_solver.cpp) applies the jump to the equilibrium part of the populations, from
// the change of each node's density and velocity between two checks (32 bytes a node instead of a
// copy of the lattice); the non-equilibrium part it leaves out adjusts within a few steps.
#include <cmath>

namespace shearperm::lbm {

/// When to jump: the last `kAgreeing` ratios of successive changes agree within `kRatioSpread`
/// (relative) and lie in (0, kMaxRatio] (a monotone approach, not an oscillation or a stall).
struct ExtrapolationRule {
  static constexpr int kAgreeing = 3;
  static constexpr double kRatioSpread = 0.01;
  static constexpr double kMaxRatio = 0.98;  // beyond, r/(1 - r) > 49 amplifies the other modes too much
};

/// The ratio history of one scalar measure of the state (the mean velocity along the flow).
class GeometricTail {
 public:
  /// Everything the history holds (a plain struct, so that a checkpoint can store it as bytes).
  struct State {
    double value = 0, change = 0, ratio[ExtrapolationRule::kAgreeing] = {};  // ratio[0] the latest
    int ratios = 0;
    bool have_value = false, have_change = false;
  };

  /// Records the measure at a check; returns the factor r/(1 - r) to jump by, or 0 for no jump.
  double observe(double value) {
    if (s_.have_value) {
      const double change = value - s_.value;
      if (s_.have_change && s_.change != 0) push_ratio(change / s_.change);
      s_.change = change, s_.have_change = true;
    }
    s_.value = value, s_.have_value = true;
    if (s_.ratios < ExtrapolationRule::kAgreeing) return 0;
    for (const double r : s_.ratio)
      if (!(r > 0 && r <= ExtrapolationRule::kMaxRatio) || std::abs(r - s_.ratio[0]) > ExtrapolationRule::kRatioSpread * s_.ratio[0]) return 0;
    return s_.ratio[0] / (1 - s_.ratio[0]);
  }
  /// The predicted limit of the measure after a jump by `factor` (the last value plus factor × its change).
  double limit(double factor) const { return s_.value + factor * s_.change; }
  /// Forgets the history (after a jump the changes start afresh).
  void reset() { s_ = State{}; }
  const State& state() const { return s_; }
  void restore(const State& s) { s_ = s; }

 private:
  void push_ratio(double r) {
    for (int i = ExtrapolationRule::kAgreeing - 1; i > 0; --i) s_.ratio[i] = s_.ratio[i - 1];
    s_.ratio[0] = r;
    if (s_.ratios < ExtrapolationRule::kAgreeing) ++s_.ratios;
  }
  State s_;
};

}  // namespace shearperm::lbm
