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
  /// Records the measure at a check; returns the factor r/(1 - r) to jump by, or 0 for no jump.
  double observe(double value) {
    if (have_value_) {
      const double change = value - value_;
      if (have_change_ && change_ != 0) push_ratio(change / change_);
      change_ = change, have_change_ = true;
    }
    value_ = value, have_value_ = true;
    if (ratios_ < ExtrapolationRule::kAgreeing) return 0;
    for (int i = 0; i < ExtrapolationRule::kAgreeing; ++i)
      if (!(ratio_[i] > 0 && ratio_[i] <= ExtrapolationRule::kMaxRatio) ||
          std::abs(ratio_[i] - ratio_[0]) > ExtrapolationRule::kRatioSpread * ratio_[0])
        return 0;
    return ratio_[0] / (1 - ratio_[0]);
  }
  /// The predicted limit of the measure after a jump by `factor` (the last value plus factor × its change).
  double limit(double factor) const { return value_ + factor * change_; }
  /// Forgets the history (after a jump the changes start afresh).
  void reset() { *this = GeometricTail{}; }

  // the state, for checkpoints
  struct Saved {
    double value = 0, change = 0, ratio[ExtrapolationRule::kAgreeing] = {};
    int ratios = 0;
    bool have_value = false, have_change = false;
  };
  Saved save() const {
    Saved s{value_, change_, {}, ratios_, have_value_, have_change_};
    for (int i = 0; i < ExtrapolationRule::kAgreeing; ++i) s.ratio[i] = ratio_[i];
    return s;
  }
  void restore(const Saved& s) {
    value_ = s.value, change_ = s.change, ratios_ = s.ratios, have_value_ = s.have_value, have_change_ = s.have_change;
    for (int i = 0; i < ExtrapolationRule::kAgreeing; ++i) ratio_[i] = s.ratio[i];
  }

 private:
  void push_ratio(double r) {
    for (int i = ExtrapolationRule::kAgreeing - 1; i > 0; --i) ratio_[i] = ratio_[i - 1];
    ratio_[0] = r;
    if (ratios_ < ExtrapolationRule::kAgreeing) ++ratios_;
  }
  double value_ = 0, change_ = 0, ratio_[ExtrapolationRule::kAgreeing] = {};
  int ratios_ = 0;
  bool have_value_ = false, have_change_ = false;
};

}  // namespace shearperm::lbm
