// The jump along the slowest mode (lbm/mode_extrapolation.hpp): exact on a geometric sequence, never
// taken on a sequence that is not geometric; in the solver it reaches the same converged k in fewer
// steps, and a checkpoint between jumps resumes bit for bit.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

#include "lbm/mode_extrapolation.hpp"
#include "lbm/permeability.hpp"

using namespace shearperm::lbm;

namespace {
/// Observes x_n = limit + amplitude r^n for n = 0 … count-1; returns the last factor.
double observe_geometric(GeometricTail& tail, double limit, double amplitude, double r, int count) {
  double factor = 0;
  for (int n = 0; n < count; ++n) factor = tail.observe(limit + amplitude * std::pow(r, n));
  return factor;
}

/// Pressure-driven flow along x through a 64 x 12 x 12 random pore space (each voxel solid with
/// probability 0.35), walls on the four sides: long and tortuous, so the pressure field settles
/// slowly (one mode dominating the approach, as in a DEM cell).
PermeabilityRequest random_request() {
  PermeabilityRequest r;
  r.n = {64, 12, 12};
  r.dx = 1e-5;
  std::mt19937 rng(11);
  std::bernoulli_distribution solid(0.35);
  r.solid.resize(64 * 12 * 12);
  for (auto& v : r.solid) v = solid(rng) ? 255 : 0;
  r.boundary = Boundary::pressure;
  r.max_steps = 200000;
  return r;
}
}  // namespace

TEST(GeometricTail, JumpLandsOnTheLimitOfAGeometricSequence) {
  for (const double r : {0.3, 0.8, 0.95}) {
    GeometricTail tail;
    // three ratios need five values; the fifth gives the factor
    EXPECT_EQ(observe_geometric(tail, 5.0, 2.0, r, 4), 0.0);
    tail.reset();
    const double factor = observe_geometric(tail, 5.0, 2.0, r, 5);
    ASSERT_GT(factor, 0.0) << r;
    EXPECT_NEAR(factor, r / (1 - r), 1e-9 * r / (1 - r));
    EXPECT_NEAR(tail.limit(factor), 5.0, 1e-12) << r;
  }
}

TEST(GeometricTail, NoJumpOnOscillationStallOrMixedModes) {
  GeometricTail oscillating;
  EXPECT_EQ(observe_geometric(oscillating, 1.0, 1.0, -0.5, 8), 0.0);
  GeometricTail stalled;  // r = 0.99: r/(1 - r) = 99 would amplify everything else
  EXPECT_EQ(observe_geometric(stalled, 1.0, 1.0, 0.99, 8), 0.0);
  GeometricTail mixed;  // two modes of similar weight: the ratios still drift by more than 1%
  double factor = 0;
  for (int n = 0; n < 5; ++n) factor = mixed.observe(1.0 + std::pow(0.8, n) + std::pow(0.5, n));
  EXPECT_EQ(factor, 0.0);
}

// The fixed point is the update's own: the jumps change the path, not where it ends. Both runs stop
// on the same test (k changes by less than 1e-7 between checks). That test leaves the tail of the
// approach, r/(1 - r) ≈ 16 times the last change here (measured: +1.59e-6 without the jumps,
// -1.74e-6 with them against a run converged to 1e-12): both must land within 3e-6, the jumps no
// farther than twice the plain run, in at most three quarters of its steps (measured 12,600 -> 5,600).
TEST(ModeExtrapolation, SameConvergedKInFewerSteps) {
  PermeabilityRequest reference = random_request();
  reference.tolerance = 1e-12;
  reference.extrapolate = false;
  const PermeabilityResult exact = compute_permeability(reference);
  ASSERT_TRUE(exact.converged);
  PermeabilityRequest plain = random_request();
  plain.tolerance = 1e-7;
  plain.extrapolate = false;
  PermeabilityRequest jumping = plain;
  jumping.extrapolate = true;
  const PermeabilityResult without = compute_permeability(plain), with = compute_permeability(jumping);
  ASSERT_TRUE(without.converged && with.converged);
  std::printf("[ extrapolation ] steps %ld -> %ld (%ld jumps); k - k_exact: %+.2e without, %+.2e with\n", without.steps, with.steps,
              with.flow.extrapolations, without.k / exact.k - 1, with.k / exact.k - 1);
  EXPECT_EQ(without.flow.extrapolations, 0);
  EXPECT_GE(with.flow.extrapolations, 1);
  EXPECT_LE(with.steps, 3 * without.steps / 4);
  EXPECT_NEAR(without.k / exact.k, 1.0, 3e-6);
  EXPECT_NEAR(with.k / exact.k, 1.0, 3e-6);
  EXPECT_LE(std::abs(with.k / exact.k - 1), 2 * std::abs(without.k / exact.k - 1));
}

// The jumps' history (the ratios, the last check's ρ and u) travels in the checkpoint: a run stopped
// between two jumps and resumed makes the same jumps and ends with the same bits.
TEST(ModeExtrapolation, ResumeBetweenJumpsIsBitIdentical) {
  const auto path = std::filesystem::temp_directory_path() / ("shearperm_jump_ck_" + std::to_string(::getpid()));
  std::filesystem::remove(path);
  PermeabilityRequest whole = random_request();
  whole.tolerance = 1e-14;  // not reached: every run goes to max_steps
  whole.max_steps = 8000;
  const PermeabilityResult reference = compute_permeability(whole);
  PermeabilityRequest first = whole;
  first.max_steps = 3000;
  first.checkpoint = path.string();
  first.checkpoint_interval_s = 0;
  const PermeabilityResult before = compute_permeability(first);
  PermeabilityRequest second = whole;
  second.checkpoint = path.string();
  second.resume = true;
  const PermeabilityResult after = compute_permeability(second);
  std::filesystem::remove(path);
  EXPECT_GE(before.flow.extrapolations, 1);  // a jump on each side of the checkpoint
  EXPECT_GE(after.flow.extrapolations, 1);
  EXPECT_EQ(before.flow.extrapolations + after.flow.extrapolations, reference.flow.extrapolations);
  EXPECT_EQ(after.flow.resumed_from, 3000);
  EXPECT_EQ(std::memcmp(&after.k, &reference.k, sizeof(double)), 0) << after.k << " vs " << reference.k;
  EXPECT_EQ(std::memcmp(after.flow.ux.data(), reference.flow.ux.data(), reference.flow.ux.size() * sizeof(double)), 0);
}
