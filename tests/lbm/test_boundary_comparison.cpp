// `--bc pressure` (the paper's: pressure on the two faces, no-slip on the four others) against
// `--bc periodic` with and without `--mirror`, on the same DEM-like image. The three answer
// different questions, and the test records by how much they differ (docs: README, "Permeability").
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "lbm/permeability.hpp"
#include "dem_like_cell.hpp"

using namespace shearperm;

TEST(BoundaryComparison, PressureAgainstPeriodicAndMirroredOnDemLikeCell) {
  const voxel::Image image = test::dem_like_cell();  // 4 grains across, 10 voxels per grain at 0.05 mm

  lbm::PermeabilityRequest r;
  r.n = image.grid.n;
  r.solid = image.data;
  r.dx = image.grid.dx;
  r.tolerance = 1e-7;
  const double k_pressure = lbm::compute_permeability(r).k;
  r.boundary = lbm::Boundary::periodic;
  const double k_periodic = lbm::compute_permeability(r).k;
  r.mirror = true;
  const double k_mirror = lbm::compute_permeability(r).k;
  std::printf("[ bc ] k pressure %.4e, periodic %.4e (x%.3f), periodic mirrored %.4e (x%.3f) m²\n", k_pressure, k_periodic,
              k_periodic / k_pressure, k_mirror, k_mirror / k_pressure);
  // no-slip side walls cost the pressure set-up about one pore width of wall friction around the
  // perimeter; the periodic image is continuous across every face, so its k is the larger. The
  // README's 1.14x and 1.18x, to the digits stated (regression values of this packing and seed).
  EXPECT_GT(k_pressure, 0.0);
  EXPECT_NEAR(k_periodic / k_pressure, 1.14, 0.005);
  EXPECT_NEAR(k_mirror / k_pressure, 1.18, 0.005);
}
