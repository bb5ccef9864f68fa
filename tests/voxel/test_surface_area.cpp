// Surface area of unions of balls: the two reference methods against exact formulas and each other,
// then the voxel Crofton estimate against them (its bias charted against resolution).
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "voxel/crofton_surface.hpp"
#include "voxel/morphology.hpp"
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

// The exact pore volume of a cell from its spheres: stratified sampling against the volumes of a
// hemisphere (the box through the centre) and of two overlapping balls (2 V_ball - lens, the lens
// of equal balls at distance d being π (4r + d)(2r - d)² / 12).
TEST(SurfaceReference, UnionVolumeOfClippedAndOverlappingBalls) {
  const double r = 1e-3;
  const Box upper{{-r, -r, 0}, {r, r, r}};  // the hemisphere's bounding box
  const auto half = union_volume_monte_carlo({Sphere{0, 0, 0, r}}, upper, 100, 1);
  const double half_exact = 2 * kPi * r * r * r / 3;
  EXPECT_NEAR(half.volume, half_exact, 3 * half.std_error);
  EXPECT_LT(half.std_error, 2e-3 * half_exact);
  const double d = 1.2e-3;
  const double pair_exact = 2 * 4 * kPi * r * r * r / 3 - kPi * (4 * r + d) * (2 * r - d) * (2 * r - d) / 12;
  const Box all{{-1.5e-3, -1.5e-3, -1.5e-3}, {2.7e-3, 1.5e-3, 1.5e-3}};
  const auto pair = union_volume_monte_carlo({{0, 0, 0, r}, {d, 0, 0, r}}, all, 120, 2);
  EXPECT_NEAR(pair.volume, pair_exact, 3 * pair.std_error);
  EXPECT_THROW(union_volume_monte_carlo({}, all, 0, 1), shearperm::InputError);
  EXPECT_THROW(union_volume_monte_carlo({}, Box{{0, 0, 0}, {1, 0, 1}}, 10, 1), shearperm::InputError);
}

// S/V must divide the area by the pore volume of the region the area was counted in. A Boolean
// model clipped to a 4 mm box is statistically the same everywhere, so its exact S/V (the union's
// area inside the box over the box's pore volume, from the spheres) is what the voxels must give.
// Dividing by the whole image's pore volume is low by about 2.0 dx / L (the border strips outside
// the lines' regions, crofton_surface.hpp): 5% at 0.1 mm; the region's pore volume removes it, and what is left is
// Crofton's own error on creases, falling with dx.
TEST(SurfaceToPoreVolume, BooleanModelMatchesTheExactSpheresOnceNormalisedOverTheCroftonRegion) {
  const Box box{{0, 0, 0}, {4e-3, 4e-3, 4e-3}};
  Box region = box;
  for (int a = 0; a < 3; ++a) region.lo[a] -= 6e-4, region.hi[a] += 6e-4;
  const auto spheres = random_spheres(region, 80, 3e-4, 6e-4, 4);
  const auto exact = sphere_pore_measures(spheres_meeting_box(spheres, box, {false, false, false}, box), box, 20000, 200, 7);
  const double exact_sv = exact.surface_to_pore_volume;
  EXPECT_LT(exact.surface_to_pore_volume_std_error, 2e-3 * exact_sv);
  // {dx, tolerance on the normalised S/V}: Crofton's own loss on the creases, first order in dx
  // (measured -2.6%, -1.2%, -0.56%)
  const std::pair<double, double> cases[] = {{1e-4, 0.03}, {5e-5, 0.015}, {2.5e-5, 0.008}};
  double previous_error = 0;
  for (const auto& [dx, tolerance] : cases) {
    VoxelizeSpec s;
    s.box = box, s.dx = dx, s.method = VoxelMethod::raster;
    const PoreMeasures m = measure_pore_space(voxelize(spheres, s));
    const double whole_image_sv = m.surface_area / m.pore_volume;
    std::printf("[ S/V ] Boolean model, dx = %.3g mm: region %+.2f%%, whole image %+.2f%%, porosity %+.2f%% of the exact\n", dx * 1e3,
                100 * (m.surface_to_pore_volume / exact_sv - 1), 100 * (whole_image_sv / exact_sv - 1), 100 * (m.porosity / exact.porosity - 1));
    EXPECT_NEAR(m.surface_to_pore_volume, exact_sv, tolerance * exact_sv) << dx;
    EXPECT_NEAR(whole_image_sv / m.surface_to_pore_volume, 1 - 2.007 * dx / 4e-3, 0.5 * dx / 4e-3) << "the border bias it removes";
    EXPECT_NEAR(m.surface_density, exact.surface_area / box.volume(), tolerance * exact.surface_area / box.volume()) << dx;
    const double error = m.surface_to_pore_volume / exact_sv - 1;
    EXPECT_LT(error, 0.0) << "a crease loses area, never gains it";
    if (previous_error != 0) {
      EXPECT_GT(previous_error / error, 1.6) << "first order: halving dx about halves the error";
      EXPECT_LT(previous_error / error, 2.6);
    }
    previous_error = error;
  }
}

// The region's volumes on images whose answer is known: an all-pore image is all region pore; an
// all-solid one has none; a single pore voxel counts fully inside, by 1/2 per shrunk axis on a face,
// so its weight in a corner is Σ_d w_d / 2^(axes d steps on).
TEST(CroftonRegion, BorderVoxelsCountByTheFractionInsideEachDirectionsRegion) {
  const VoxelGrid g{{6, 5, 4}, 1e-4, {0, 0, 0}};
  Image pore(g, kPore), solid(g, kSolid);
  const CroftonRegion all = crofton_region(pore);
  EXPECT_DOUBLE_EQ(all.pore_volume, all.volume);
  EXPECT_LT(all.volume, g.box().volume());
  EXPECT_GT(all.volume, voxel_centre_hull(g.box(), g.dx).volume());
  EXPECT_EQ(crofton_region(solid).pore_volume, 0.0);
  Image corner = solid;
  corner.at(0, 0, 0) = kPore;
  double expected = 0;
  for (const CroftonDirection& d : crofton_directions()) {
    const int axes = (d.step[0] != 0) + (d.step[1] != 0) + (d.step[2] != 0);
    expected += d.weight * std::ldexp(1.0, -axes);
  }
  EXPECT_NEAR(crofton_region(corner).pore_volume, expected * g.voxel_volume(), 1e-12 * g.voxel_volume());
  Image inner = solid;
  inner.at(2, 2, 2) = kPore;
  EXPECT_NEAR(crofton_region(inner).pore_volume, g.voxel_volume(), 1e-12 * g.voxel_volume());
}
