#include "lbm/body_force_flow.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "lbm/d3q19.hpp"

namespace shearperm::lbm {
namespace {

/// Collides one node's pulled populations in place (TRT; BGK when ω+ = ω-) and returns its moments.
struct Moments {
  double rho, u[3];
};

/// 2 ε:ε at one node from its pre-collision populations (see FlowField::dissipation).
double local_dissipation(const double (&f)[kQ], const Relaxation& r, const std::array<double, 3>& F) {
  double rho = 0, j[3] = {0, 0, 0};
  for (int q = 0; q < kQ; ++q) {
    rho += f[q];
    for (int a = 0; a < 3; ++a) j[a] += f[q] * kC[q][a];
  }
  const double u[3] = {(j[0] + 0.5 * F[0]) / rho, (j[1] + 0.5 * F[1]) / rho, (j[2] + 0.5 * F[2]) / rho};
  const double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
  double pi[3][3] = {};
  for (int q = 0; q < kQ; ++q) {
    const double cu = kC[q][0] * u[0] + kC[q][1] * u[1] + kC[q][2] * u[2];
    const double neq = f[q] - kW[q] * rho * (1.0 + 3.0 * cu + 4.5 * cu * cu - 1.5 * uu);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) pi[a][b] += kC[q][a] * kC[q][b] * neq;
  }
  const double scale = -1.5 * r.omega_plus / rho;
  double sum = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) sum += 2.0 * (scale * pi[a][b]) * (scale * pi[a][b]);
  return sum;
}

Moments collide(double (&f)[kQ], const Relaxation& r, const std::array<double, 3>& F) {
  double rho = 0, j[3] = {0, 0, 0};
  for (int q = 0; q < kQ; ++q) {
    rho += f[q];
    for (int a = 0; a < 3; ++a) j[a] += f[q] * kC[q][a];
  }
  Moments m{rho, {(j[0] + 0.5 * F[0]) / rho, (j[1] + 0.5 * F[1]) / rho, (j[2] + 0.5 * F[2]) / rho}};
  const double uu = m.u[0] * m.u[0] + m.u[1] * m.u[1] + m.u[2] * m.u[2];
  const double uF = m.u[0] * F[0] + m.u[1] * F[1] + m.u[2] * F[2];
  double feq[kQ], src_sym[kQ], src_anti[kQ];
  for (int q = 0; q < kQ; ++q) {
    const double cu = kC[q][0] * m.u[0] + kC[q][1] * m.u[1] + kC[q][2] * m.u[2];
    const double cF = kC[q][0] * F[0] + kC[q][1] * F[1] + kC[q][2] * F[2];
    feq[q] = kW[q] * rho * (1.0 + 3.0 * cu + 4.5 * cu * cu - 1.5 * uu);
    src_sym[q] = kW[q] * (9.0 * cu * cF - 3.0 * uF);  // Guo forcing, even part
    src_anti[q] = kW[q] * 3.0 * cF;                   // odd part
  }
  const double wp = r.omega_plus, wm = r.omega_minus;
  // rest population: symmetric only
  f[0] += -wp * (f[0] - feq[0]) + (1 - 0.5 * wp) * src_sym[0];
  for (int q = 1; q < kQ; q += 2) {
    const int o = q + 1;
    const double fp = 0.5 * (f[q] + f[o]), fm = 0.5 * (f[q] - f[o]);
    const double ep = 0.5 * (feq[q] + feq[o]), em = 0.5 * (feq[q] - feq[o]);
    const double sp = (1 - 0.5 * wp) * src_sym[q];  // src_sym is even: equal for q and o
    const double sm = (1 - 0.5 * wm) * src_anti[q]; // src_anti is odd
    const double dp = -wp * (fp - ep) + sp, dm = -wm * (fm - em) + sm;
    f[q] += dp + dm;
    f[o] += dp - dm;
  }
  return m;
}

}  // namespace

void check_stability(double max_speed, double rho_min, double rho_max, long step) {
  const std::string at = " at step " + std::to_string(step);
  if (!std::isfinite(max_speed) || !std::isfinite(rho_min) || !std::isfinite(rho_max))
    throw std::runtime_error("LBM diverged (non-finite value" + at + "); lower the driving force or raise tau");
  if (max_speed / std::sqrt(kCs2) > kMaxMach)
    throw std::runtime_error("Mach number " + std::to_string(max_speed / std::sqrt(kCs2)) + " above " + std::to_string(kMaxMach) + at +
                             ": the flow is no longer incompressible; lower the driving force (or the pressure drop)");
  if (rho_min < 0.5 || rho_max > 2.0)
    throw std::runtime_error("density left [0.5, 2]" + at + ": lower the pressure drop or the driving force");
}

FlowField solve_body_force_flow(const FluidDomain& d, const BodyForceSettings& s) {
  const std::size_t N = d.nodes();
  std::vector<double> a(kQ * N), b(kQ * N);
  for (int q = 0; q < kQ; ++q)
    for (std::size_t n = 0; n < N; ++n) a[q * N + n] = kW[q];  // rest at ρ = 1
  FlowField out;
  out.rho.assign(N, 1.0), out.ux.assign(N, 0.0), out.uy.assign(N, 0.0), out.uz.assign(N, 0.0);
  double previous = 0;
  const int axis = std::abs(s.force[0]) >= std::abs(s.force[1]) && std::abs(s.force[0]) >= std::abs(s.force[2]) ? 0
                   : std::abs(s.force[1]) >= std::abs(s.force[2])                                             ? 1
                                                                                                                : 2;
  for (out.steps = 1; out.steps <= s.max_steps; ++out.steps) {
    const bool record = out.steps % s.check_every == 0;
#pragma omp parallel for schedule(static)
    for (std::size_t n = 0; n < N; ++n) {
      double f[kQ];
      for (int q = 0; q < kQ; ++q) {
        const std::int32_t up = d.upstream[q * N + n];
        f[q] = up >= 0 ? a[q * N + static_cast<std::size_t>(up)] : a[static_cast<std::size_t>(opposite(q)) * N + n];
      }
      const Moments m = collide(f, s.relaxation, s.force);
      for (int q = 0; q < kQ; ++q) b[q * N + n] = f[q];
      if (record) {
        out.rho[n] = m.rho;
        out.ux[n] = m.u[0], out.uy[n] = m.u[1], out.uz[n] = m.u[2];
      }
    }
    a.swap(b);
    if (!record) continue;
    double sum[3] = {0, 0, 0}, vmax = 0, rho_min = 1e300, rho_max = -1e300;
    for (std::size_t n = 0; n < N; ++n) {
      sum[0] += out.ux[n], sum[1] += out.uy[n], sum[2] += out.uz[n];
      vmax = std::max(vmax, std::sqrt(out.ux[n] * out.ux[n] + out.uy[n] * out.uy[n] + out.uz[n] * out.uz[n]));
      rho_min = std::min(rho_min, out.rho[n]), rho_max = std::max(rho_max, out.rho[n]);
    }
    check_stability(vmax, rho_min, rho_max, out.steps);
    for (int c = 0; c < 3; ++c) out.superficial[c] = sum[c] / static_cast<double>(d.voxels());
    out.max_speed = vmax;
    const double now = out.superficial[axis];
    out.relative_change = std::abs(now - previous) / std::max(std::abs(now), 1e-300);
    previous = now;
    if (out.relative_change < s.tolerance) {
      out.converged = true;
      break;
    }
  }
  out.steps = std::min(out.steps, s.max_steps);
  // dissipation from the populations the next step would collide (fixed node order: deterministic)
  for (std::size_t n = 0; n < N; ++n) {
    double f[kQ];
    for (int q = 0; q < kQ; ++q) {
      const std::int32_t up = d.upstream[q * N + n];
      f[q] = up >= 0 ? a[q * N + static_cast<std::size_t>(up)] : a[static_cast<std::size_t>(opposite(q)) * N + n];
    }
    out.dissipation += local_dissipation(f, s.relaxation, s.force);
  }
  return out;
}

double permeability_from_dissipation(const FlowField& flow, const BodyForceSettings& s, int axis, std::size_t voxels) {
  const double nu = s.relaxation.viscosity();
  return nu * nu * flow.dissipation / (s.force[axis] * s.force[axis] * static_cast<double>(voxels));
}

double permeability_lattice(const FlowField& flow, const BodyForceSettings& s, int axis) {
  return s.relaxation.viscosity() * flow.superficial[axis] / s.force[axis];
}

}  // namespace shearperm::lbm
