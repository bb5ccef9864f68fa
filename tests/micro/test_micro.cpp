// Homogenization (src/micro): Eq. 3 stress on hand-made contact sets and on a DEM lattice against
// Hertz's force, exact slab porosities of a simple cubic lattice.
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "dem/world.hpp"
#include "micro/fabric.hpp"
#include "micro/slab_porosity.hpp"
#include "micro/stress.hpp"

using namespace shearperm;
using Eigen::Vector3d;

TEST(Stress, SimpleCubicContactsGiveTheLatticeFormula) {
  // one grain per cell of side d, three contacts per grain (x, y, z), normal force F each:
  // σ = diag(F d / d³) = F / d² (compression positive)
  const double d = 2e-3, F = 3.0;
  std::vector<micro::ContactForce> c;
  for (int a = 0; a < 3; ++a) c.push_back({d * Vector3d::Unit(a), F * Vector3d::Unit(a)});
  const Eigen::Matrix3d s = micro::contact_stress(c, d * d * d);
  EXPECT_TRUE(s.isApprox(F / (d * d) * Eigen::Matrix3d::Identity(), 1e-14)) << s;
  EXPECT_NEAR(micro::mean_stress(s), F / (d * d), 1e-9);
}

TEST(Stress, RotatingTheContactsRotatesTheTensor) {
  // σ(R c) = R σ(c) Rᵀ for any contact set: the definition is frame-independent
  std::vector<micro::ContactForce> c = {{Vector3d(1e-3, 2e-4, 0), Vector3d(2, 0.5, 0.1)},
                                        {Vector3d(-3e-4, 9e-4, 4e-4), Vector3d(-0.2, 3, 1)},
                                        {Vector3d(1e-4, -2e-4, 1e-3), Vector3d(0.3, -0.4, 4)}};
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<micro::ContactForce> rotated;
  for (const auto& x : c) rotated.push_back({R * x.branch, R * x.force});
  const Eigen::Matrix3d s = micro::contact_stress(c, 1e-9), sr = micro::contact_stress(rotated, 1e-9);
  EXPECT_TRUE(sr.isApprox(R * s * R.transpose(), 1e-12));
  EXPECT_THROW(micro::contact_stress(c, 0.0), std::invalid_argument);
}

TEST(Stress, CompressedDemLatticeMatchesHertz) {
  // a periodic simple cubic lattice of equal grains at spacing d = 2r - δ, at rest: every contact
  // carries Hertz's F = (4/3) E* √(r/2) δ^{3/2}, so Eq. 3 over World::contacts() gives F / d²
  const double r = 0.5e-3, delta = 1e-6, d = 2 * r - delta;
  const int n = 4;
  dem::Particles p;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) p.add(Vector3d((i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d), r, 0, 2650);
  const dem::PeriodicBox box = dem::PeriodicBox::periodic_cube(n * d);
  const dem::Material quartz{"quartz", 29e9, 0.15, 2650, 0.5, 0.0};
  dem::World w(p, {quartz}, {}, box, dem::Settings{});
  std::vector<micro::ContactForce> c;
  for (const auto& x : w.contacts()) c.push_back({x.branch, x.force_on_j});
  ASSERT_EQ(c.size(), 3u * n * n * n);
  const double e_star = quartz.shear_modulus / (1 - quartz.poisson);
  const double F = 4.0 / 3.0 * e_star * std::sqrt(0.5 * r) * std::pow(delta, 1.5);
  const Eigen::Matrix3d s = micro::contact_stress(c, box.length(0) * box.length(1) * box.length(2));
  EXPECT_TRUE(s.isApprox(F / (d * d) * Eigen::Matrix3d::Identity(), 1e-9)) << s << "\nexpected " << F / (d * d);
}

TEST(SlabPorosity, CapAndBallVolumesAreExact) {
  const double r = 2.0;
  EXPECT_NEAR(micro::sphere_slab_volume(0, r, -5, 5), 4.0 / 3.0 * std::numbers::pi * r * r * r, 1e-12);
  const double h = 0.7;  // a cap of height h: π h² (3r - h) / 3
  EXPECT_NEAR(micro::sphere_slab_volume(0, r, r - h, 10), std::numbers::pi * h * h * (3 * r - h) / 3, 1e-12);
  EXPECT_EQ(micro::sphere_slab_volume(0, r, 3, 4), 0.0);
}

TEST(SlabPorosity, SimpleCubicLatticeIsOneMinusPiOverSixInEverySlab) {
  // touching grains (spacing 2r) on a periodic lattice whose layers sit on the box faces, so every
  // grain of the first layer is cut by the face: its other half is counted through the period
  const double r = 1e-3;
  const int n = 3;
  std::vector<micro::Sphere> spheres;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) spheres.push_back({Vector3d((i + 0.5) * 2 * r, (j + 0.5) * 2 * r, k * 2 * r), r});
  const PeriodicBox box = PeriodicBox::periodic_cube(n * 2 * r);
  const double area = box.length(0) * box.length(1);
  for (const int slabs : {3, 6, 12}) {  // whole layers, half layers, quarter layers (by symmetry, pairs)
    const auto phi = micro::slab_porosity(spheres, 2, 0, box.length(2), slabs, area, box);
    double mean = 0;
    for (double v : phi) mean += v / slabs;
    EXPECT_NEAR(mean, 1 - std::numbers::pi / 6, 1e-12) << slabs;
    if (slabs == 3) {
      for (double v : phi) EXPECT_NEAR(v, 1 - std::numbers::pi / 6, 1e-12);
    }
  }
  // quarter layers: a slab from the centre plane out to r/2 holds π r² (r/2) - π (r/2)³/3 per grain
  const auto q = micro::slab_porosity(spheres, 2, 0, box.length(2), 12, area, box);
  const double cell = 4 * r * r * (r / 2);
  EXPECT_NEAR(q[0], 1 - std::numbers::pi * (r * r * r / 2 - r * r * r / 24) / cell, 1e-12);
}

TEST(Fabric, NormalsAlongKnownDirectionsGiveTheirTensorAndRose) {
  // 3 contacts at 35° and 1 at 125° in the x-y plane (one of them reversed: the same direction)
  const double a = 35 * std::numbers::pi / 180, b = 125 * std::numbers::pi / 180;
  const std::vector<Vector3d> n = {{std::cos(a), std::sin(a), 0.3}, {-std::cos(a), -std::sin(a), 0}, {2 * std::cos(a), 2 * std::sin(a), -1},
                                   {std::cos(b), std::sin(b), 0}};
  const micro::PlaneFabric f = micro::plane_fabric(n, 0, 1, 6);
  EXPECT_NEAR(f.tensor.trace(), 1, 1e-12);  // <n n> of unit vectors
  EXPECT_NEAR(f.major_direction_deg, 35, 1e-9);
  EXPECT_NEAR(f.anisotropy, 0.5, 1e-12);  // eigenvalues 3/4 and 1/4 (the two directions are orthogonal)
  EXPECT_DOUBLE_EQ(f.rose[1], 0.75);      // 30-60° bin
  EXPECT_DOUBLE_EQ(f.rose[4], 0.25);      // 120-150° bin
  // a simple-shear stress σ_xy > 0 on equal normal stresses has its major direction at 45°
  Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
  s(0, 1) = s(1, 0) = 0.3;
  EXPECT_NEAR(micro::principal_direction_deg(s, 0, 1), 45, 1e-9);
  EXPECT_THROW(micro::plane_fabric(n, 0, 0, 6), std::invalid_argument);
}
