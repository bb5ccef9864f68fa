// Checkpoint and resume: a run stopped at a checkpoint and continued gives the uninterrupted run's
// result bit for bit; a checkpoint of another run or a damaged file is refused with the file named.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <unistd.h>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "lbm/checkpoint.hpp"
#include "lbm/permeability.hpp"

using namespace shearperm::lbm;

namespace {
/// A random 24 x 12 x 12 pore space (porosity ~0.6), pressure-driven along x: open faces, ghosts and
/// walls all take part.
PermeabilityRequest random_request(Precision precision) {
  PermeabilityRequest r;
  r.n = {24, 12, 12};
  std::mt19937 rng(7);
  std::bernoulli_distribution solid(0.4);
  r.solid.resize(24 * 12 * 12);
  for (auto& v : r.solid) v = solid(rng) ? 255 : 0;
  r.dx = 1e-5;
  r.precision = precision;
  r.tolerance = 1e-14;  // not reached: every run goes to max_steps
  r.check_every = 50;
  return r;
}

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("shearperm_" + name + "_" + std::to_string(::getpid()));
}

void expect_same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
}

/// Runs `whole_steps` steps in one go and as `first_steps` then the rest from a checkpoint (one at
/// every check), and expects the two results to share every bit.
void expect_resume_matches(Precision precision, long check_every, long first_steps, long whole_steps) {
  const auto path = temp_file("ck");
  std::filesystem::remove(path);
  PermeabilityRequest whole = random_request(precision);
  whole.check_every = check_every;
  whole.max_steps = whole_steps;
  const PermeabilityResult reference = compute_permeability(whole);

  PermeabilityRequest first = whole;  // "killed" after first_steps, a checkpoint at every check
  first.max_steps = first_steps;
  first.checkpoint = path.string();
  first.checkpoint_interval_s = 0;
  (void)compute_permeability(first);
  ASSERT_TRUE(std::filesystem::exists(path));

  PermeabilityRequest second = whole;
  second.checkpoint = path.string();
  second.resume = true;
  const PermeabilityResult resumed = compute_permeability(second);
  EXPECT_EQ(resumed.flow.resumed_from, first_steps);
  EXPECT_EQ(resumed.flow.steps_run, whole_steps - first_steps);
  EXPECT_EQ(resumed.steps, reference.steps);
  EXPECT_EQ(std::memcmp(&resumed.k, &reference.k, sizeof(double)), 0) << resumed.k << " vs " << reference.k;
  EXPECT_EQ(resumed.relative_change, reference.relative_change);
  EXPECT_EQ(resumed.k_dissipation, reference.k_dissipation);
  expect_same_bits(resumed.flow.ux, reference.flow.ux);
  expect_same_bits(resumed.flow.rho, reference.flow.rho);
  std::filesystem::remove(path);
}
}  // namespace

class CheckpointResume : public ::testing::TestWithParam<Precision> {};

TEST_P(CheckpointResume, ContinuedRunEqualsUninterruptedBitForBit) { expect_resume_matches(GetParam(), 50, 300, 600); }

// In-place streaming leaves the populations in other slots after an odd step than after an even
// one: a checkpoint written after an odd number of steps must resume as exactly.
TEST_P(CheckpointResume, ContinuedFromAnOddStepEqualsUninterruptedBitForBit) { expect_resume_matches(GetParam(), 25, 275, 550); }

INSTANTIATE_TEST_SUITE_P(Storage, CheckpointResume, ::testing::Values(Precision::double_, Precision::single));

TEST(CheckpointResume, ForeignOrDamagedCheckpointIsRefusedNamingTheFile) {
  const auto path = temp_file("ck_bad");
  PermeabilityRequest r = random_request(Precision::double_);
  r.max_steps = 100;
  r.checkpoint = path.string();
  r.checkpoint_interval_s = 0;
  (void)compute_permeability(r);

  PermeabilityRequest other = r;  // another tau: another history
  other.tau = 0.8;
  other.resume = true;
  other.max_steps = 200;
  try {
    (void)compute_permeability(other);
    ADD_FAILURE() << "a checkpoint of another run was accepted";
  } catch (const shearperm::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }

  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 8);  // truncated
  other.tau = r.tau;
  EXPECT_THROW((void)compute_permeability(other), shearperm::InputError);
  std::ofstream(path, std::ios::binary) << "not a checkpoint";
  EXPECT_THROW((void)read_checkpoint(path), shearperm::InputError);
  std::filesystem::remove(path);
  EXPECT_FALSE(read_checkpoint(path).has_value());  // absent: a fresh start
}
