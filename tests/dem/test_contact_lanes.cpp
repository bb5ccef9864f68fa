// The vector contact kernel (dem/contact_lanes.hpp) against the one-pair loop: the lanes' cube root
// against the C library's, and one force evaluation of a sheared assembly (Thornton-Randall
// memories on every branch, sliding and sticking contacts) by both kernels from the same saved
// state, at every instruction-set level this CPU runs: the same law, so the same forces, torques
// and contact states to round-off (the lanes take their own cube root), and every level the same
// bits as every other (the kernel is compiled without contracted multiply-adds).
#include <omp.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <utility>
#include <random>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>

#include "dem/contact_lanes.hpp"
#include "dem/simple_shear.hpp"
#include "jittered_lattice.hpp"

using namespace shearperm;
using namespace shearperm::dem;

namespace {

/// The levels to test: those at or below this CPU's best.
std::vector<LaneIsa> runnable_levels() {
  std::vector<LaneIsa> out;
  for (LaneIsa isa : {LaneIsa::sse2, LaneIsa::avx2, LaneIsa::avx512})
    if (runnable_lane_isa(isa) == isa) out.push_back(isa);
  return out;
}

/// |a - b| in units of the last place of b.
double ulps(double a, double b) {
  if (b == 0) return a == 0 ? 0 : INFINITY;
  return std::fabs(a - b) / (std::nextafter(b, INFINITY) - b);
}

constexpr double kPitch = 1e-3;  // m
constexpr int kNx = 12, kNy = 12, kNz = 8;

SimpleShear make_shear(ContactKernel kernel, LaneIsa isa) {
  PeriodicBox cell;
  // test_thread_split.cpp's lattice, smaller (the kernel's test needs contacts, not threads); every
  // third grain is of material 1, frictionless, so blocks of lanes mix frictional and frictionless contacts
  const Particles grains = test_inputs::jittered_lattice(kNx, kNy, kNz, kPitch, 5, cell, [](int x, int y, int z) { return (x + y + z) % 3 == 0 ? 1 : 0; });
  Settings s;
  s.safety = 0.3;
  s.contact_kernel = kernel, s.lane_isa = isa;
  ShearSettings sh;
  sh.platen_thickness = 2 * kPitch;
  sh.shear_rate = 50;  // 1/s
  return SimpleShear(grains, {Material{"quartz", 29e9, 0.15, 2650, 0.5, 0.12}, Material{"smooth", 29e9, 0.15, 2650, 0.0, 0.12}}, cell, s, sh);
}

struct Evaluation {
  std::vector<Vec3> force, torque;  // by grain
  Energy energy;
  std::string state;  // the saved World after the step (contact states included)
};

Evaluation step_with(ContactKernel kernel, LaneIsa isa, const std::string& saved) {
  SimpleShear test = make_shear(kernel, isa);
  std::istringstream in(saved);
  test.load(in);
  test.step();
  Evaluation out;
  const World& w = test.world();
  for (std::size_t g = 0; g < w.particles().size(); ++g)
    out.force.push_back(w.particles().force[w.index_of(g)]), out.torque.push_back(w.particles().torque[w.index_of(g)]);
  out.energy = w.energy();
  std::ostringstream state;
  test.save(state);
  out.state = state.str();
  return out;
}

}  // namespace

TEST(CubeRoot, LanesAgreeWithTheLibrary) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> exponent(-1074, 1023), unit(0, 1);
  std::vector<double> x = {0, 1, 8, 27, 0.125, DBL_MIN, 4.9e-324, DBL_MAX, 0x1p-1000, 0x1.fffffffffffffp-1001};
  for (int k = 0; k < 200000; ++k) x.push_back(k % 2 ? std::exp2(exponent(rng)) : unit(rng));
  for (LaneIsa isa : runnable_levels()) {
    std::vector<double> y(x.size());
    cube_root_lanes(isa, x.data(), y.data(), x.size());
    double worst = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      worst = std::max(worst, ulps(y[k], std::cbrt(x[k])));
      ASSERT_LE(ulps(y[k], std::cbrt(x[k])), 4.0) << lane_isa_name(isa) << ": x = " << x[k];
    }
    EXPECT_EQ(y[0], 0.0);
    std::printf("[ CubeRoot ] %s: largest error %.1f ulp over %zu values\n", lane_isa_name(isa).c_str(), worst, x.size());
  }
}

TEST(VectorKernel, SameForcesAndStatesAsThePairByPairLoopAtEveryLevel) {
  const int max_threads = omp_get_max_threads();
  omp_set_num_threads(1);
  SimpleShear start = make_shear(ContactKernel::scalar, LaneIsa::automatic);
  for (int k = 0; k < 400; ++k) start.step();  // tangential springs on most contacts, some sliding
  std::ostringstream saved;
  start.save(saved);
  const Evaluation scalar = step_with(ContactKernel::scalar, LaneIsa::automatic, saved.str());
  double largest = 0;
  for (const Vec3& f : scalar.force) largest = std::max(largest, f.norm());
  ASSERT_GT(largest, 0.0);
  std::vector<Evaluation> levels;
  for (LaneIsa isa : runnable_levels()) {
    const Evaluation lanes = step_with(ContactKernel::vector, isa, saved.str());
    double worst = 0;
    for (std::size_t g = 0; g < scalar.force.size(); ++g) {
      worst = std::max(worst, (scalar.force[g] - lanes.force[g]).norm() / largest);
      ASSERT_LE((scalar.force[g] - lanes.force[g]).norm(), 1e-14 * largest) << lane_isa_name(isa) << ", grain " << g;
      ASSERT_LE((scalar.torque[g] - lanes.torque[g]).norm(), 1e-14 * largest * kPitch) << lane_isa_name(isa) << ", grain " << g;
    }
    EXPECT_NEAR(lanes.energy.elastic, scalar.energy.elastic, 1e-14 * scalar.energy.elastic) << lane_isa_name(isa);
    EXPECT_NEAR(lanes.energy.friction, scalar.energy.friction, 1e-12 * std::fabs(scalar.energy.friction)) << lane_isa_name(isa);
    EXPECT_NEAR(lanes.energy.viscous, scalar.energy.viscous, 1e-12 * scalar.energy.viscous) << lane_isa_name(isa);
    std::printf("[ VectorKernel ] %s: largest |F_vector - F_scalar| / max |F| = %.1e\n", lane_isa_name(isa).c_str(), worst);
    // the kernel is compiled without contracted multiply-adds: every level does the same arithmetic
    if (!levels.empty()) {
      EXPECT_EQ(lanes.force, levels.front().force) << lane_isa_name(isa) << " against sse2";
      EXPECT_EQ(lanes.state, levels.front().state) << lane_isa_name(isa) << " against sse2: the saved contact states";
    }
    levels.push_back(lanes);
  }
  omp_set_num_threads(max_threads);
}

TEST(VectorKernel, ASavedRunResumesBitForBit) {
  // the kernel keeps no state of its own between steps (its touching list is remade every step),
  // so a run saved and loaded continues with the same bits as one that never stopped
  SimpleShear run = make_shear(ContactKernel::vector, LaneIsa::automatic);
  for (int k = 0; k < 200; ++k) run.step();
  std::ostringstream saved;
  run.save(saved);
  for (int k = 0; k < 100; ++k) run.step();
  std::ostringstream straight;
  run.save(straight);
  SimpleShear resumed = make_shear(ContactKernel::vector, LaneIsa::automatic);
  std::istringstream in(saved.str());
  resumed.load(in);
  for (int k = 0; k < 100; ++k) resumed.step();
  std::ostringstream after_resume;
  resumed.save(after_resume);
  EXPECT_EQ(after_resume.str(), straight.str());
}

TEST(VectorKernel, EveryLevelTakesTheSameStepsAsContactsOpenAndClose) {
  // many steps, so that contacts open (the first pass releases them: at AVX-512 by its own
  // gathering code) and close: every level the same bits as SSE2 (the one-pair first pass)
  const int max_threads = omp_get_max_threads();
  omp_set_num_threads(1);
  SimpleShear start = make_shear(ContactKernel::vector, LaneIsa::sse2);
  for (int k = 0; k < 400; ++k) start.step();
  std::ostringstream saved;
  start.save(saved);
  std::string reference;
  for (LaneIsa isa : runnable_levels()) {
    SimpleShear run = make_shear(ContactKernel::vector, isa);
    std::istringstream in(saved.str());
    run.load(in);
    std::size_t opened = 0, closed = 0;
    auto pairs_of = [&run] {
      std::vector<std::pair<int, int>> out;
      for (const World::Contact& c : run.world().contacts()) out.emplace_back(c.i, c.j);
      std::sort(out.begin(), out.end());
      return out;
    };
    std::vector<std::pair<int, int>> before = pairs_of();
    for (int k = 0; k < 1500; ++k) {
      run.step();
      const std::vector<std::pair<int, int>> after = pairs_of();
      std::vector<std::pair<int, int>> gone, added;
      std::set_difference(before.begin(), before.end(), after.begin(), after.end(), std::back_inserter(gone));
      std::set_difference(after.begin(), after.end(), before.begin(), before.end(), std::back_inserter(added));
      opened += gone.size(), closed += added.size();
      before = after;
    }
    EXPECT_GT(opened, 100u) << lane_isa_name(isa) << ": contacts that opened (the release path)";
    EXPECT_GT(closed, 100u) << lane_isa_name(isa);
    std::ostringstream state;
    run.save(state);
    if (reference.empty()) reference = state.str();
    else EXPECT_EQ(state.str(), reference) << lane_isa_name(isa) << " against sse2 after 1500 steps";
    std::printf("[ VectorKernel ] %s: %zu contacts opened, %zu closed in 1500 steps\n", lane_isa_name(isa).c_str(), opened, closed);
  }
  omp_set_num_threads(max_threads);
}
