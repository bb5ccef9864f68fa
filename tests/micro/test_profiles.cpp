// Height profiles and the shear-band locator (src/micro/profiles, shear_band) on fields with exact
// answers: a lattice cut along a non-periodic axis, a uniform shear, a tanh band of known centre and
// width, hand-made slab contacts, and the paper's Table 1 layout of unit cells.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "micro/profiles.hpp"
#include "micro/shear_band.hpp"
#include "micro/slab_porosity.hpp"

using namespace shearperm;
using Eigen::Vector3d;

TEST(SlabPorosity, NonPeriodicAxisCountsEachSphereOnce) {
  // a simple cubic lattice, periodic in x and z only, sliced along y between its tangent planes
  const double r = 0.5e-3;
  const int n = 4;
  std::vector<micro::Sphere> spheres;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) spheres.push_back({Vector3d((2 * i + 1) * r, (2 * j + 1) * r, (2 * k + 1) * r), r});
  PeriodicBox box = PeriodicBox::periodic_cube(2 * n * r);
  box.periodic[1] = false;
  const double area = box.length(0) * box.length(2);
  for (double v : micro::slab_porosity(spheres, 1, 0, 2 * n * r, n, area, box)) EXPECT_NEAR(v, 1 - std::numbers::pi / 6, 1e-12);
  // a slab beyond the lattice is empty
  EXPECT_NEAR(micro::slab_porosity(spheres, 1, 2 * n * r, 3 * n * r, 1, area, box).front(), 1.0, 1e-15);
}

TEST(Profiles, UniformShearGivesItsStrainInEverySlabAcrossAnEmptyOne) {
  const micro::Slabs slabs{0, 10e-3, 10};
  std::vector<double> y, dx;
  const double gamma = 0.02;
  for (int g = 0; g < 200; ++g) {
    const double yg = 10e-3 * (g + 0.5) / 200;
    if (slabs.of(yg) == 4) continue;  // slab 4 holds no grain: bridged linearly
    y.push_back(yg), dx.push_back(gamma * yg + 1e-4);
  }
  const std::vector<double> mean = micro::slab_mean(slabs, y, dx);
  EXPECT_TRUE(std::isnan(mean[4]));
  EXPECT_NEAR(mean[0], gamma * 0.5e-3 + 1e-4, 1e-15);
  for (double e : micro::strain_increment(slabs, mean)) EXPECT_NEAR(e, gamma, 1e-12);
  EXPECT_EQ(slabs.of(10e-3), -1);
  EXPECT_THROW(micro::slab_mean(slabs, y, {1.0}), std::invalid_argument);
}

TEST(Profiles, SlabStressCountsEachContactInItsSlab) {
  const micro::Slabs slabs{0, 2e-3, 2};
  const double area = 4e-6;
  const std::vector<micro::SlabContact> c = {{{Vector3d(0, 1e-3, 0), Vector3d(0, 5, 0)}, 0.5e-3},
                                             {{Vector3d(1e-3, 0, 0), Vector3d(2, 0, 0)}, 1.5e-3},
                                             {{Vector3d(0, 1e-3, 0), Vector3d(0, 5, 0)}, 3e-3}};  // outside
  const auto s = micro::slab_stress(slabs, c, area);
  const double v = 1e-3 * area;
  EXPECT_NEAR(s[0](1, 1), 5e-3 / v, 1e-6);
  EXPECT_NEAR(s[0](0, 0), 0, 1e-12);
  EXPECT_NEAR(s[1](0, 0), 2e-3 / v, 1e-6);
  EXPECT_NEAR(s[1](1, 1), 0, 1e-12);
}

TEST(ShearBand, TanhBandIsFoundAtItsCentreWithItsWidth) {
  // u_x(y) = Δ/2 (1 + tanh((y - c)/w)): Δε_xy = Δ/(2w) sech²((y - c)/w), rotation -Δε_xy/2; the
  // edges, where Δε_xy falls to the mean Δ/H, are c ± w acosh(√(H/(2w)))
  const double height = 60e-3, c = 41.3e-3, w = 4e-3, total = 1.2e-3;
  const micro::Slabs slabs{0, height, 120};
  std::vector<double> y, dx, rot;
  for (int g = 0; g < 24000; ++g) {
    const double yg = height * (g + 0.5) / 24000, s = (yg - c) / w;
    y.push_back(yg), dx.push_back(0.5 * total * (1 + std::tanh(s)));
    rot.push_back(-0.25 * total / w / std::pow(std::cosh(s), 2));
  }
  const auto strain = micro::strain_increment(slabs, micro::slab_mean(slabs, y, dx));
  const micro::Band b = micro::locate_band(slabs, micro::slab_mean(slabs, y, rot), strain, total / height);
  EXPECT_NEAR(b.centre, c, slabs.width());
  const double half = w * std::acosh(std::sqrt(height / (2 * w)));
  EXPECT_NEAR(b.lower, c - half, 0.5 * slabs.width());
  EXPECT_NEAR(b.upper, c + half, 0.5 * slabs.width());
  EXPECT_NEAR(b.thickness, 2 * half, slabs.width());
  EXPECT_NEAR(b.half_maximum_width, 2 * w * std::acosh(std::sqrt(2.0)), slabs.width());
  EXPECT_NEAR(b.peak_strain_increment, total / (2 * w), 0.01 * total / (2 * w));
  EXPECT_THROW(micro::locate_band(slabs, rot, strain, 0.0), std::invalid_argument);
}

TEST(ShearBand, UnitCellsFollowThePapersTable1) {
  micro::Band b;
  b.centre = 40e-3, b.lower = 33e-3, b.upper = 47e-3;
  const auto cells = micro::paper_unit_cells(b, 10e-3, 4e-3, 4e-3, 2e-3, 60e-3);
  ASSERT_EQ(cells.size(), 12u);
  // the paper: x = 16.7, 20.7, 24.7 mm about the most rotated grain; y = mid-plane, ±4 mm, host
  EXPECT_EQ(cells[0].zone, "shear band");
  EXPECT_NEAR(cells[0].centre.x(), 6e-3, 1e-15);
  EXPECT_NEAR(cells[2].centre.x(), 14e-3, 1e-15);
  EXPECT_NEAR(cells[1].centre.y(), 40e-3, 1e-15);
  EXPECT_EQ(cells[3].zone, "upper transition");
  EXPECT_NEAR(cells[3].centre.y(), 44e-3, 1e-15);
  EXPECT_NEAR(cells[6].centre.y(), 36e-3, 1e-15);
  EXPECT_EQ(cells[9].zone, "host matrix");
  EXPECT_NEAR(cells[9].centre.y(), 2e-3 + 0.5 * 31e-3, 1e-15);  // more room below the band: half-way down
  for (const auto& cell : cells) EXPECT_NEAR(cell.centre.z(), 4e-3, 1e-15);
  b.centre = 6e-3;  // the transition row would reach into the bottom platen
  EXPECT_THROW(micro::paper_unit_cells(b, 0, 0, 4e-3, 2e-3, 60e-3), std::invalid_argument);
}
