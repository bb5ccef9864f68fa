// Pore-space measures against exact values: topology of shapes with known Euler numbers, the
// 6/26 duality identity, percolation, porosity of a simple cubic array, Crofton area of balls.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "voxel/crofton_surface.hpp"
#include "voxel/euler_number.hpp"
#include "voxel/generators.hpp"
#include "voxel/morphology.hpp"
#include "voxel/pore_clusters.hpp"
#include "voxel/voxelize.hpp"

using namespace shearperm::voxel;

namespace {
VoxelGrid cube_grid(std::int64_t nx, std::int64_t ny, std::int64_t nz, double dx = 1.0) {
  VoxelGrid g;
  g.n = {nx, ny, nz};
  g.dx = dx;
  return g;
}
std::array<double, 3> mid(const VoxelGrid& g) {
  return {0.5 * static_cast<double>(g.n[0]) * g.dx, 0.5 * static_cast<double>(g.n[1]) * g.dx, 0.5 * static_cast<double>(g.n[2]) * g.dx};
}
}  // namespace

TEST(EulerLut, ElementaryConfigurations) {
  for (int conn : {6, 26}) {
    const auto lut = euler_lut_times8(conn);
    EXPECT_EQ(lut[0], 0);
    int sum_single = 0;
    for (int b = 0; b < 8; ++b) sum_single += lut[1 << b];
    EXPECT_EQ(sum_single, 8);  // a single voxel is seen by 8 windows, once at each corner: χ = 1
  }
  Image one(cube_grid(3, 3, 3), kSolid);
  one.at(1, 1, 1) = kPore;
  EXPECT_EQ(euler_number(one, 6), 1);
  EXPECT_EQ(euler_number(one, 26), 1);
  one.at(2, 2, 2) = kPore;  // touching at a corner: two 6-components, one 26-component
  EXPECT_EQ(euler_number(one, 6), 2);
  EXPECT_EQ(euler_number(one, 26), 1);
  one.at(2, 2, 2) = kSolid;
  one.at(2, 2, 1) = kPore;  // touching along an edge
  EXPECT_EQ(euler_number(one, 6), 2);
  EXPECT_EQ(euler_number(one, 26), 1);
}

TEST(Euler, BallIsOneAndBallCavityIsTwo) {
  const VoxelGrid g = cube_grid(30, 30, 30);
  const Image pore_ball = ball_image(g, mid(g), 11.3, kPore, kSolid);
  EXPECT_EQ(euler_number(pore_ball, 6), 1);
  EXPECT_EQ(euler_number(pore_ball, 26), 1);
  // a solid ball inside pore: one pore component enclosing one object, χ = N - C + H = 1 - 0 + 1
  const Image solid_ball = ball_image(g, mid(g), 11.3, kSolid, kPore);
  EXPECT_EQ(euler_number(solid_ball, 6), 2);
  EXPECT_EQ(euler_number(solid_ball, 26), 2);
}

TEST(Euler, TorusShellAndTheirComplements) {
  const VoxelGrid g = cube_grid(44, 44, 20);
  // pore torus in solid: one component, one loop: χ = 0
  const Image pore_torus = torus_image(g, mid(g), 13.0, 5.2, kPore, kSolid);
  EXPECT_EQ(euler_number(pore_torus, 6), 0);
  EXPECT_EQ(euler_number(pore_torus, 26), 0);
  // solid torus in pore: the pore wraps through the ring (C = 1) and encloses it (H = 1): χ = 1
  const Image solid_torus = torus_image(g, mid(g), 13.0, 5.2, kSolid, kPore);
  EXPECT_EQ(euler_number(solid_torus, 6), 1);
  EXPECT_EQ(euler_number(solid_torus, 26), 1);
  // solid spherical shell in pore: outer pore (N=1, H=1) + inner cavity (N=1): χ = 3
  const VoxelGrid gs = cube_grid(34, 34, 34);
  const Image shell = shell_image(gs, mid(gs), 8.2, 13.1, kSolid, kPore);
  EXPECT_EQ(euler_number(shell, 6), 3);
  EXPECT_EQ(euler_number(shell, 26), 3);
  // the cavity does not percolate: percolating porosity = porosity - cavity volume fraction
  const PoreClusters c = label_pore_clusters(shell);
  ASSERT_EQ(c.count(), 2u);
  const double cavity = static_cast<double>(std::min(c.size[0], c.size[1])) / static_cast<double>(shell.data.size());
  for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(percolating_porosity(shell, c, a), porosity(shell) - cavity);
}

// Digital duality: the 26-Euler number of a set plus one equals the 6-Euler number of its complement
// within the padded box (here: the image inverted, with the padding layer made explicit as a frame).
TEST(Euler, SixTwentySixDualityOnRandomImages) {
  std::mt19937_64 rng(42);
  for (double p_pore : {0.2, 0.5, 0.8}) {
    const VoxelGrid g = cube_grid(17, 13, 11);
    Image img(g);
    std::bernoulli_distribution pore(p_pore);
    for (auto& v : img.data) v = pore(rng) ? kPore : kSolid;
    Image dual(cube_grid(19, 15, 13), kPore);  // frame of pore = the padding of `img`
    for (std::int64_t k = 0; k < 11; ++k)
      for (std::int64_t j = 0; j < 13; ++j)
        for (std::int64_t i = 0; i < 17; ++i) dual.at(i + 1, j + 1, k + 1) = img.at(i, j, k) == kPore ? kSolid : kPore;
    EXPECT_EQ(euler_number(img, 26) + 1, euler_number(dual, 6)) << "p = " << p_pore;
    EXPECT_EQ(euler_number(img, 6) + 1, euler_number(dual, 26)) << "p = " << p_pore;
  }
}

TEST(Percolation, OpenAndBlockedChannel) {
  const VoxelGrid g = cube_grid(40, 12, 12);
  Image channel(g, kSolid);
  for (std::int64_t k = 3; k < 9; ++k)
    for (std::int64_t j = 3; j < 9; ++j)
      for (std::int64_t i = 0; i < 40; ++i) channel.at(i, j, k) = kPore;
  PoreMeasures open = measure_pore_space(channel);
  EXPECT_DOUBLE_EQ(open.percolating_porosity[0], open.porosity);
  EXPECT_DOUBLE_EQ(open.percolating_porosity[1], 0.0);
  EXPECT_DOUBLE_EQ(open.percolating_porosity[2], 0.0);
  EXPECT_EQ(open.euler_6, 1);
  for (std::int64_t k = 3; k < 9; ++k)
    for (std::int64_t j = 3; j < 9; ++j)
      for (std::int64_t i = 18; i < 22; ++i) channel.at(i, j, k) = kSolid;  // the plug
  const PoreMeasures blocked = measure_pore_space(channel);
  EXPECT_GT(blocked.porosity, 0.0);
  EXPECT_DOUBLE_EQ(blocked.percolating_porosity[0], 0.0);
  EXPECT_EQ(blocked.pore_clusters, 2);
  EXPECT_EQ(blocked.euler_6, 2);
  EXPECT_EQ(blocked.euler_26, 2);
}

// Touching spheres of a simple cubic array: porosity 1 - π/6, approached as the resolution grows.
TEST(Porosity, SimpleCubicArrayConvergesToOneMinusPiOverSix) {
  const double exact = 1.0 - std::numbers::pi / 6.0;
  const double a = 1e-3;
  const Box cell{{0, 0, 0}, {2 * a, 2 * a, 2 * a}};
  const auto spheres = simple_cubic_array(cell, 2, 0.5 * a);
  // the README's errors at 8, 16, 32 and 64 voxels per sphere, each to one unit of its last digit
  // (a lattice-point count: the same on every machine)
  const std::pair<int, double> stated[] = {{8, 2.3e-2}, {16, 7.7e-3}, {32, 3.0e-3}, {64, 4.5e-4}};  // nodes per a
  double first_error = 0, last_error = 0;
  for (const auto& [n, value] : stated) {
    VoxelizeSpec s;
    s.box = cell;
    s.dx = a / n;
    s.method = VoxelMethod::raster;
    s.periodic = {true, true, true};
    s.cell = cell;
    const double phi = porosity(voxelize(spheres, s));
    const double error = std::abs(phi - exact);
    std::printf("[ SC array ] %2d voxels per sphere: porosity %.6f, error %.2e\n", n, phi, error);
    EXPECT_NEAR(error, value, value < 1e-3 ? 1e-5 : value < 1e-2 ? 1e-4 : 1e-3) << n;
    if (n == 8) first_error = error;
    last_error = error;
  }
  EXPECT_LT(last_error, first_error / 8);
}

// Crofton with 13 directions on balls with sub-voxel centres: within 1% of 4πr² from r = 10 voxels,
// and the README's 0.07% at r = 20 and 0.02% at r = 40 (mean of three centres, to 0.01%).
TEST(Crofton, BallAreaWithinOnePercentAndConverging) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> offset(0.0, 1.0);
  double error_at_5 = 0, error_at_40 = 0;
  for (double r : {5.0, 10.0, 20.0, 40.0}) {
    double mean_abs = 0;
    const int trials = 3;
    for (int t = 0; t < trials; ++t) {
      const auto n = static_cast<std::int64_t>(2 * r + 6);
      const VoxelGrid g = cube_grid(n, n, n);
      auto c = mid(g);
      for (auto& ci : c) ci += offset(rng) - 0.5;
      const double area = crofton_surface_area(ball_image(g, c, r, kPore, kSolid));
      mean_abs += std::abs(area / (4 * std::numbers::pi * r * r) - 1) / trials;
    }
    std::printf("[ Crofton ] ball r = %4.1f voxels: mean |relative error| %.4f\n", r, mean_abs);
    if (r >= 10) { EXPECT_LT(mean_abs, 0.01) << "r = " << r; }
    if (r == 5) { EXPECT_NEAR(mean_abs, 0.015, 0.001); }    // the README's 1.5%
    if (r == 10) { EXPECT_NEAR(mean_abs, 0.0039, 0.0001); }  // and 0.39%
    if (r == 20) { EXPECT_NEAR(mean_abs, 0.0007, 0.0001); }
    if (r == 40) { EXPECT_NEAR(mean_abs, 0.0002, 0.0001); }
    if (r == 5) error_at_5 = mean_abs;
    if (r == 40) error_at_40 = mean_abs;
  }
  EXPECT_LT(error_at_40, error_at_5);
  EXPECT_LT(error_at_40, 0.003);
}

TEST(Crofton, UnitsAndImageBorder) {
  // a pore slab between two solid slabs: the two planar interfaces, seen by 13 directions. Each
  // plane normal to an axis gets 2·(w_axis + 4 w_face/√2 + 4 w_cube/√3) per unit area: the known
  // 7% under-estimate of 13-direction Crofton for axis-aligned planes (it is exact on average over
  // orientations, see the ball test).
  const double dx = 2e-5;
  Image slab(cube_grid(10, 10, 10, dx), kSolid);
  for (std::int64_t k = 4; k < 7; ++k)
    for (std::int64_t j = 0; j < 10; ++j)
      for (std::int64_t i = 0; i < 10; ++i) slab.at(i, j, k) = kPore;
  // the weights from the literature, not from the code: the Voronoi areas (fractions of 4π) of the
  // axis, face-diagonal and cube-diagonal directions on the unit sphere, Legland, Kiêu & Devaux (2007,
  // Image Anal. Stereol. 26:83), each counted for a direction and its opposite
  const double w_axis = 2 * 0.04577789120476, w_face = 2 * 0.03698062787608, w_cube = 2 * 0.03519563978232;
  const auto& d = crofton_directions();
  for (int q = 0; q < 13; ++q) EXPECT_DOUBLE_EQ(d[static_cast<std::size_t>(q)].weight, q < 3 ? w_axis : q < 9 ? w_face : w_cube) << q;
  const double per_area = 2 * (w_axis + 4 * w_face / std::sqrt(2.0) + 4 * w_cube / std::sqrt(3.0));
  EXPECT_NEAR(per_area, 0.9266, 1e-4);
  // counts: axis z: 100 columns x 2 planes; face diagonals with a z step: 9·10 pairs; cube diagonals: 9·9
  const double expected = 2 * 2 * (w_axis * 100 + 4 * w_face * 90 / std::sqrt(2.0) + 4 * w_cube * 81 / std::sqrt(3.0)) * dx * dx;
  EXPECT_NEAR(crofton_surface_area(slab), expected, 1e-12 * expected);
  Image all_pore(cube_grid(5, 5, 5, dx), kPore);
  EXPECT_DOUBLE_EQ(crofton_surface_area(all_pore), 0.0);  // the image border is not surface
}
