// The force loop's thread split on the shear's own geometry, for both contact kernels (scalar and
// vector, dem/contact_lanes.hpp): above the World's 2,048-grain threshold, with y bounded by the
// platens (so the spatial sort takes the non-periodic axis slowest, dem/world.cpp sort_axes), one
// thread against two give the same force and torque on every grain to 1e-12 of the largest force, and the grains' forces sum to zero (Newton's third
// law: the platens are grains, there is no gravity, no mass damping and no external force).
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "dem/simple_shear.hpp"
#include "jittered_lattice.hpp"

using namespace shearperm;
using namespace shearperm::dem;

namespace {

constexpr double kPitch = 1e-3;  // m, lattice spacing
constexpr int kNx = 14, kNy = 14, kNz = 12;

struct Sheared {
  std::vector<Vec3> force, torque;  // by original grain number
};

SimpleShear make_shear(ContactKernel kernel) {
  PeriodicBox cell;
  const Particles grains = test_inputs::jittered_lattice(kNx, kNy, kNz, kPitch, 11, cell, [](int, int, int) { return 0; });  // 2,352 grains
  Settings s;
  s.safety = 0.3;
  s.contact_kernel = kernel;
  s.record_contacts = false;
  ShearSettings sh;
  sh.platen_thickness = 2 * kPitch;
  sh.shear_rate = 50;  // 1/s: a few hundred steps reach tangential springs on most contacts
  return SimpleShear(grains, {Material{"quartz", 29e9, 0.15, 2650, 0.5, 0.12}}, cell, s, sh);
}

/// One step on `threads` threads from the saved state `sheared` (a trajectory is chaotic: round-off
/// of another summation order grows, so the two thread counts are compared on the same state).
Sheared step_on(int threads, const std::string& sheared, ContactKernel kernel) {
  omp_set_num_threads(threads);
  SimpleShear test = make_shear(kernel);
  std::istringstream in(sheared);
  test.load(in);
  test.step();
  const World& w = test.world();
  Sheared out;
  for (std::size_t g = 0; g < w.particles().size(); ++g) {
    out.force.push_back(w.particles().force[w.index_of(g)]);
    out.torque.push_back(w.particles().torque[w.index_of(g)]);
  }
  return out;
}

}  // namespace

TEST(ThreadSplit, TwoThreadsGiveOneThreadsForcesOnTheShearGeometry) {
  const int max_threads = omp_get_max_threads();
  ASSERT_GE(kNx * kNy * kNz, 2048) << "below the World's threshold the force loop runs on one thread";
  for (const ContactKernel kernel : {ContactKernel::scalar, ContactKernel::vector}) {
  SCOPED_TRACE(kernel == ContactKernel::scalar ? "scalar kernel" : "vector kernel");
  omp_set_num_threads(1);
  SimpleShear start = make_shear(kernel);
  for (int k = 0; k < 400; ++k) start.step();
  std::ostringstream saved;
  start.save(saved);
  const Sheared one = step_on(1, saved.str(), kernel), two = step_on(2, saved.str(), kernel);
  omp_set_num_threads(max_threads);
  double largest = 0, sum_norm = 0;
  Vec3 sum = Vec3::Zero();
  for (const Vec3& f : one.force) largest = std::max(largest, f.norm()), sum += f, sum_norm += f.norm();
  ASSERT_GT(largest, 0.0);
  std::size_t loaded = 0;
  double worst = 0;
  for (std::size_t g = 0; g < one.force.size(); ++g) {
    loaded += one.force[g].norm() > 0;
    worst = std::max(worst, (one.force[g] - two.force[g]).norm() / largest);
    ASSERT_LE((one.force[g] - two.force[g]).norm(), 1e-12 * largest) << "grain " << g;
    ASSERT_LE((one.torque[g] - two.torque[g]).norm(), 1e-12 * largest * kPitch) << "grain " << g;
  }
  std::printf("[ ThreadSplit ] %zu grains, %zu loaded; largest |F1 - F2| / max |F| = %.1e\n", one.force.size(), loaded, worst);
  EXPECT_GT(loaded, one.force.size() * 4 / 5);  // a contact network, not a gas
  // every contact force acts on two grains with opposite signs: the sum is round-off of the sum
  EXPECT_LE(sum.norm(), 1e-12 * sum_norm) << "sum of all grain forces " << sum.transpose();
  }
}
