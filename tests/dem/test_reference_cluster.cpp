// Regression: forces and torques on a small dense cluster (27 spheres, 3 x 3 x 3, slightly
// compressed, random radii and spins, friction and viscosity on, both tangential laws) after 200
// steps, against values stored in tests/dem/data/cluster27_reference.csv. The stored values were
// made by this code (SHEARPERM_WRITE_REFERENCE=1 rewrites them); they catch unintended changes of
// the contact law, not physics errors (the other tests do that).
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "dem/world.hpp"

using namespace shearperm::dem;

namespace {

World cluster(TangentialModel law) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1, 1);
  Particles p;
  const double r = 1e-3, spacing = 1.999e-3;  // 0.05% overlap along the lattice
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        p.add(Vec3(i * spacing, j * spacing, k * spacing), r * (1 + 2e-4 * u(rng)), 0, 2650);
        p.velocity.back() = 0.05 * Vec3(u(rng), u(rng), u(rng));
        p.angular_velocity.back() = 50 * Vec3(u(rng), u(rng), u(rng));
      }
  Settings s;
  s.dt = 2e-8;
  s.tangential = law;
  return World(p, {{"quartz", 29e9, 0.15, 2650, 0.5, 0.12}}, {Plane{0, Vec3(0, 0, -0.99e-3), Vec3(0, 0, 1)}}, PeriodicBox{}, s);
}

}  // namespace

TEST(ReferenceCluster, ForcesMatchTheStoredValues) {
  const std::string path = std::string(SHEARPERM_TEST_DATA) + "/cluster27_reference.csv";
  std::ostringstream now;
  now.precision(17);
  for (const TangentialModel law : {TangentialModel::thornton_randall, TangentialModel::mindlin}) {
    World w = cluster(law);
    for (int s = 0; s < 200; ++s) w.step();
    for (std::size_t i = 0; i < w.particles().size(); ++i) {
      const Vec3& f = w.particles().force[i];
      const Vec3& t = w.particles().torque[i];
      now << f.x() << ' ' << f.y() << ' ' << f.z() << ' ' << t.x() << ' ' << t.y() << ' ' << t.z() << '\n';
    }
  }
  if (std::getenv("SHEARPERM_WRITE_REFERENCE")) {
    std::ofstream(path) << now.str();
    GTEST_SKIP() << "reference rewritten: " << path;
  }
  std::ifstream stored(path);
  ASSERT_TRUE(stored) << path;
  std::istringstream fresh(now.str());
  double a = 0, b = 0;
  double scale[2] = {0, 0};  // the largest stored force (N) and torque (N m): each kind to its own scale
  std::vector<std::pair<double, double>> values;
  const auto kind = [](std::size_t k) { return k % 6 < 3 ? 0 : 1; };  // columns fx fy fz tx ty tz
  while (fresh >> a && stored >> b) {
    scale[kind(values.size())] = std::max(scale[kind(values.size())], std::abs(b));
    values.emplace_back(a, b);
  }
  ASSERT_EQ(values.size(), 2u * 27u * 6u);
  ASSERT_GT(scale[0], 1.0);   // the cluster is loaded (forces of order newtons)
  ASSERT_GT(scale[1], 1e-5);  // and friction turns the spinning grains (torques of order F r)
  for (std::size_t k = 0; k < values.size(); ++k)
    EXPECT_NEAR(values[k].first, values[k].second, 1e-9 * scale[kind(k)]) << (kind(k) == 0 ? "force" : "torque") << " value " << k;
}
