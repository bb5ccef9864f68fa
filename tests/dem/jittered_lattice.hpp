#pragma once
// A test input: a jittered simple cubic lattice whose face neighbours overlap by up to 0.2% of the
// pitch, periodic in x, y, z as a compacted assembly is (SimpleShear cuts the platens from it).
#include <random>

#include "core/periodic_box.hpp"
#include "dem/particles.hpp"

namespace shearperm::dem::test_inputs {

/// nx × ny × nz grains of density 2650 kg/m³ at `pitch` (m), radii 0.5 pitch (1.001 ± 0.001), centres
/// jittered by ±5e-4 pitch (seeded by `seed`); grain (x, y, z) of material `material_of(x, y, z)`.
/// Sets `cell` to the lattice's periodic box.
template <class MaterialOf>
Particles jittered_lattice(int nx, int ny, int nz, double pitch, unsigned seed, PeriodicBox& cell, MaterialOf material_of) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Particles p;
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        const Vec3 at = pitch * Vec3(x + 0.5 + 5e-4 * u(rng), y + 0.5 + 5e-4 * u(rng), z + 0.5 + 5e-4 * u(rng));
        p.add(at, 0.5 * pitch * (1.001 + 1e-3 * u(rng)), material_of(x, y, z), 2650);
      }
  cell.lo = Vec3::Zero();
  cell.hi = pitch * Vec3(nx, ny, nz);
  cell.periodic = {true, true, true};
  return p;
}

}  // namespace shearperm::dem::test_inputs
