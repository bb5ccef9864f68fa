// Surface area of unions of balls: the two reference methods against exact formulas and each other,
// then the voxel Crofton estimate against them (its bias charted against resolution).
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "voxel/crofton_surface.hpp"
#include "voxel/generators.hpp"
#include "voxel/periodic_images.hpp"
#include "voxel/surface_reference.hpp"
#include "voxel/voxelize.hpp"

using namespace shearperm::voxel;
constexpr double kPi = std::numbers::pi;

TEST(SurfaceReference, ExactAreasOfClippedAndOverlappingBalls) {
  const double r = 1e-3;
  // half a sphere: the box cuts through the centre
  const Box upper{{-2e-3, -2e-3, 0}, {2e-3, 2e-3, 2e-3}};
  const auto half = union_surface_area_monte_carlo({Sphere{0, 0, 0, r}}, upper, 200000, 1);
  EXPECT_NEAR(half.area, 2 * kPi * r * r, 4 * half.std_error);
  // two equal balls at distance d: each loses a cap of height h = r - d/2 (area 2πrh)
  const double d = 1.2e-3, h = r - d / 2;
  const double exact = 2 * (4 * kPi * r * r - 2 * kPi * r * h);
  const std::vector<Sphere> pair{{0, 0, 0, r}, {d, 0, 0, r}};
  const Box all{{-3e-3, -3e-3, -3e-3}, {4e-3, 3e-3, 3e-3}};
  const auto mc = union_surface_area_monte_carlo(pair, all, 200000, 2);
  EXPECT_NEAR(mc.area, exact, 4 * mc.std_error);
  if (!cgal_available()) GTEST_SKIP() << "built without CGAL";
  const auto mesh = union_surface_area_cgal(pair, all, 3);
  std::printf("[ CGAL ] two balls: mesh %.5f, extrapolated %.5f of exact\n", mesh.area_mesh / exact, mesh.area / exact);
  EXPECT_LT(mesh.area_mesh, exact);  // an inscribed mesh is smaller
  EXPECT_NEAR(mesh.area, exact, 2e-3 * exact);
  const auto clipped = union_surface_area_cgal({Sphere{0, 0, 0, r}}, upper, 3);
  EXPECT_NEAR(clipped.area, 2 * kPi * r * r, 3e-3 * 2 * kPi * r * r);
}

namespace {
/// A DEM-like 4 mm periodic cell of the paper's PSD (about 100 grains of D50 = 1 mm).
std::vector<Sphere> dem_like_cell(const Box& cell) {
  DenseRandomSpec spec;
  spec.cell = cell;
  spec.seed = 3;
  return dense_random_packing(spec).spheres;
}
double crofton_area(const std::vector<Sphere>& spheres, const Box& cell, double dx) {
  VoxelizeSpec s;
  s.box = cell;
  s.dx = dx;
  s.method = VoxelMethod::raster;
  s.periodic = {true, true, true};
  s.cell = cell;
  return crofton_surface_area(voxelize(spheres, s));
}
}  // namespace

// Overlapping grains (a Boolean model): the intersections are creases, not tangent contacts, and
// Crofton at 0.05 mm (radii 6-12 voxels) is within 2% of the exact-geometry reference.
TEST(Crofton, BooleanModelWithinTwoPercentAtFiftyMicrons) {
  const Box box{{0, 0, 0}, {4e-3, 4e-3, 4e-3}};
  Box region = box;
  for (int a = 0; a < 3; ++a) region.lo[a] -= 6e-4, region.hi[a] += 6e-4;
  const auto spheres = random_spheres(region, 80, 3e-4, 6e-4, 4);
  const double dx = 5e-5;
  VoxelizeSpec s;
  s.box = box;
  s.dx = dx;
  s.method = VoxelMethod::raster;
  const double crofton = crofton_surface_area(voxelize(spheres, s));
  const auto ref = union_surface_area_monte_carlo(spheres_meeting_box(spheres, voxel_centre_hull(box, dx), {false, false, false}, box),
                                                  voxel_centre_hull(box, dx), 20000, 5);
  std::printf("[ Crofton ] Boolean model at 0.05 mm: %.4f of the Monte-Carlo reference\n", crofton / ref.area);
  EXPECT_NEAR(crofton, ref.area, 0.02 * ref.area);
  EXPECT_NEAR(crofton / ref.area, 0.997, 0.001);  // the README's "0.3% below", seeded reference
  if (!cgal_available()) GTEST_SKIP() << "built without CGAL";
  const Box hull = voxel_centre_hull(box, dx);
  const auto mesh = union_surface_area_cgal(spheres_meeting_box(spheres, hull, {false, false, false}, box), hull, 2);
  std::printf("[ Crofton ] Boolean model at 0.05 mm: %.4f of the CGAL reference\n", crofton / mesh.area);
  EXPECT_NEAR(crofton / mesh.area, 0.999, 0.001);  // the README's "0.1% below CGAL's"
}

// Touching grains (DEM-like): the two references agree (CGAL vs Monte Carlo at 0.05 mm), and every gap narrower than about a voxel near a contact is filled in the
// image, which removes surface around each contact; the loss is first order in dx (~6% at 0.05 mm
// for D50 = 1 mm, 20 voxels per diameter) and within 2% only from 0.0125 mm on.
TEST(Crofton, DemLikeCellBiasFallsFirstOrderWithResolution) {
  const Box cell{{0, 0, 0}, {4e-3, 4e-3, 4e-3}};
  const auto grains = dem_like_cell(cell);
  double previous = 0;
  // the README's table, −13.4%, −6.7%, −3.2%, −1.6%, each to 0.1% (one packing, seed 3, and seeded
  // Monte-Carlo references: regression values of the first-order law asserted below)
  const std::pair<double, double> stated[] = {{1e-4, -0.134}, {5e-5, -0.067}, {2.5e-5, -0.032}, {1.25e-5, -0.016}};
  for (const auto& [dx, stated_bias] : stated) {
    const Box clip = voxel_centre_hull(cell, dx);
    const auto ref = union_surface_area_monte_carlo(spheres_meeting_box(grains, clip, {true, true, true}, cell), clip, 20000, 6);
    const double bias = crofton_area(grains, cell, dx) / ref.area - 1;
    std::printf("[ Crofton ] DEM-like cell, dx = %.4g mm: bias %+.2f%%\n", dx * 1e3, 100 * bias);
    EXPECT_LT(bias, 0.0);  // surface is lost, never gained
    EXPECT_NEAR(bias, stated_bias, 0.001) << dx;
    if (previous != 0) {
      EXPECT_GT(previous / bias, 1.5) << "first order: halving dx about halves the bias";
      EXPECT_LT(previous / bias, 2.7);
    }
    if (dx == 5e-5) {
      EXPECT_GT(bias, -0.09);
      if (cgal_available()) {
        const auto mesh = union_surface_area_cgal(spheres_meeting_box(grains, clip, {true, true, true}, cell), clip, 2);
        std::printf("[ Crofton ] DEM-like cell, dx = 0.05 mm: %.4f of the CGAL reference\n", crofton_area(grains, cell, dx) / mesh.area);
        EXPECT_NEAR(mesh.area, ref.area, 1e-3 * ref.area);  // the README's "within 0.1%"
      }
    }
    if (dx == 1.25e-5) { EXPECT_GT(bias, -0.02); }
    previous = bias;
  }
}
