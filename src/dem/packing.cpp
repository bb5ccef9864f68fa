#include "dem/packing.hpp"

#include "core/contact_stress.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace shearperm::dem {

Particles sparse_random_packing(const LogNormalPsd& psd, const PeriodicBox& cell, double solid_fraction, int material, double density,
                                std::uint64_t seed) {
  if (!(solid_fraction > 0 && solid_fraction <= 0.3)) throw std::invalid_argument("sparse packing: solid fraction must be in (0, 0.3]");
  for (int a = 0; a < 3; ++a)
    if (!(cell.length(a) > 0)) throw std::invalid_argument("sparse packing: the cell needs positive lengths");
  std::mt19937_64 rng(seed);
  std::vector<double> d = sample_diameters(psd, solid_fraction * cell.length(0) * cell.length(1) * cell.length(2), rng);
  std::sort(d.begin(), d.end(), std::greater<>());
  std::uniform_real_distribution<double> u(0, 1);
  Particles p;
  // a coarse grid of the largest diameter keeps the overlap test local
  const double h = d.empty() ? 1 : d.front();
  std::array<int, 3> n{};
  for (int a = 0; a < 3; ++a) n[a] = std::max(1, static_cast<int>(cell.length(a) / h));
  std::vector<std::vector<int>> grid(static_cast<std::size_t>(n[0] * n[1] * n[2]));
  const auto cell_of = [&](const Vec3& x, int a) { return std::min(n[a] - 1, static_cast<int>((x[a] - cell.lo[a]) / cell.length(a) * n[a])); };
  for (double di : d) {
    const double r = 0.5 * di;
    bool placed = false;
    for (int attempt = 0; attempt < 100000 && !placed; ++attempt) {
      const Vec3 x(cell.lo[0] + u(rng) * cell.length(0), cell.lo[1] + u(rng) * cell.length(1), cell.lo[2] + u(rng) * cell.length(2));
      const int c[3] = {cell_of(x, 0), cell_of(x, 1), cell_of(x, 2)};
      bool free = true;
      for (int dz = -1; dz <= 1 && free; ++dz)
        for (int dy = -1; dy <= 1 && free; ++dy)
          for (int dx = -1; dx <= 1 && free; ++dx) {
            const int g[3] = {(c[0] + dx + n[0]) % n[0], (c[1] + dy + n[1]) % n[1], (c[2] + dz + n[2]) % n[2]};
            for (int k : grid[static_cast<std::size_t>(g[0] + n[0] * (g[1] + n[1] * g[2]))])
              if (cell.minimum_image(x - p.position[static_cast<std::size_t>(k)]).norm() < r + p.radius[static_cast<std::size_t>(k)]) {
                free = false;
                break;
              }
          }
      if (!free) continue;
      grid[static_cast<std::size_t>(c[0] + n[0] * (c[1] + n[1] * c[2]))].push_back(static_cast<int>(p.size()));
      p.add(x, r, material, density);
      placed = true;
    }
    if (!placed) throw std::runtime_error("sparse packing: no free place for a grain after 100000 tries; lower the solid fraction");
  }
  return p;
}

Eigen::Matrix3d world_stress(const World& w) {
  std::vector<BranchForce> forces;
  for (const World::Contact& c : w.contacts()) forces.push_back({c.branch, c.force_on_j});
  const PeriodicBox& b = w.box();
  return contact_stress(forces, b.length(0) * b.length(1) * b.length(2));
}

CompactionResult compact_isotropic(World& w, const CompactionSettings& s) {
  CompactionResult out;
  long held = 0;
  double sigma = 0;
  const long every = std::max(1L, s.measure_every);
  for (out.steps = 0; out.steps < s.max_steps && held < s.hold_steps; ++out.steps) {
    if (out.steps % every == 0) {
      sigma = world_stress(w).trace() / 3;
      const double error = std::clamp((s.target_mean_stress - sigma) / s.target_mean_stress, -1.0, 1.0);
      const double rate = -s.max_rate * error;  // shrink below the target, relax above
      w.set_box_strain_rate(Vec3(rate, rate, rate));
      if (s.progress) s.progress(out.steps, sigma);
      held = std::abs(sigma - s.target_mean_stress) < s.tolerance * s.target_mean_stress ? held + every : 0;
    }
    w.step();
  }
  w.set_box_strain_rate(Vec3::Zero());
  out.reached = held >= s.hold_steps;
  out.stress = world_stress(w);
  out.mean_stress = out.stress.trace() / 3;
  double v = 0;
  for (double r : w.particles().radius) v += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const PeriodicBox& b = w.box();
  out.solid_fraction = v / (b.length(0) * b.length(1) * b.length(2));
  out.coordination = 2.0 * static_cast<double>(w.contacts().size()) / static_cast<double>(w.particles().size());
  return out;
}

}  // namespace shearperm::dem
