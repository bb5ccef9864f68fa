#pragma once
// Relaxation rates of the two collision operators.
//  - BGK (the paper's Eqs. 9-12): one rate ω = 1/τ.
//  - TRT (Ginzburg 2008): ω+ = 1/τ relaxes the symmetric part (sets ν = (τ - ½)/3), ω- the
//    antisymmetric part, chosen through the "magic" parameter Λ = (1/ω+ - ½)(1/ω- - ½). With
//    Λ = 3/16 half-way bounce-back puts the wall exactly half-way for Poiseuille flow and the
//    permeability does not depend on τ (Ginzburg & d'Humières 2003; Pan, Luo & Miller 2006).
#include <stdexcept>

namespace shearperm::lbm {

struct Relaxation {
  double omega_plus = 1;   // symmetric (viscous) rate
  double omega_minus = 1;  // antisymmetric rate
  double viscosity() const { return (1.0 / omega_plus - 0.5) / 3.0; }  // lattice units
};

/// Throws std::invalid_argument for tau <= 0.5.
inline Relaxation bgk(double tau) {
  if (!(tau > 0.5)) throw std::invalid_argument("tau must exceed 0.5");
  return {1.0 / tau, 1.0 / tau};
}

inline Relaxation trt(double tau, double magic = 3.0 / 16.0) {
  if (!(tau > 0.5)) throw std::invalid_argument("tau must exceed 0.5");
  if (!(magic > 0)) throw std::invalid_argument("TRT magic parameter must be positive");
  return {1.0 / tau, 1.0 / (magic / (tau - 0.5) + 0.5)};
}

}  // namespace shearperm::lbm
