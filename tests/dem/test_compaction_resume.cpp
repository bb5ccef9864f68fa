// The compaction's checkpoint: a compaction saved midway (IsotropicCompaction::save beside
// World::save), loaded into a fresh World and compaction built from the same sparse grains, ends
// bit for bit where the uninterrupted one ends: every grain's position and velocity, the step and
// phase counters, the restrains. Checkpoints in the approach and in the relaxation (FIRE, the
// servo's aim, the enthalpy's cell degrees of freedom), for both relaxations.
#include <cstring>
#include <sstream>

#include <gtest/gtest.h>

#include "dem/packing.hpp"

using namespace shearperm;
using namespace shearperm::dem;

namespace {

struct Case {
  Particles sparse;
  PeriodicBox cell = PeriodicBox::periodic_cube(6e-3);
  Material material{"quartz", 29e9, 0.15, 2650, 0.0, 0.12};  // frictionless, the paper's damping
  CompactionSettings settings;
  explicit Case(CompactionSettings::Relax relax) {
    sparse = sparse_random_packing(LogNormalPsd::from_d10(0.8e-3, 0.6e-3), cell, 0.2, 0, 2650, 5);
    settings.relax = relax;
    settings.max_unbalanced = 1e-2, settings.max_kinetic_to_elastic = 1e-4, settings.hold_steps = 200;  // a short test
  }
  World world() const { return World(sparse, {material}, {}, cell, Settings{}); }
};

bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(a.data(), b.data(), 3 * sizeof(double)) == 0; }

void expect_same_grains(const World& a, const World& b) {
  ASSERT_EQ(a.particles().size(), b.particles().size());
  for (std::size_t id = 0; id < a.particles().size(); ++id) {
    const std::size_t i = a.index_of(id), j = b.index_of(id);
    ASSERT_TRUE(same_bits(a.particles().position[i], b.particles().position[j])) << "position of grain " << id;
    ASSERT_TRUE(same_bits(a.particles().velocity[i], b.particles().velocity[j])) << "velocity of grain " << id;
    ASSERT_TRUE(same_bits(a.particles().angular_velocity[i], b.particles().angular_velocity[j])) << "angular velocity of grain " << id;
  }
  EXPECT_TRUE(same_bits(a.box().lo, b.box().lo) && same_bits(a.box().hi, b.box().hi)) << "the cell";
}

}  // namespace

class CompactionResume : public ::testing::TestWithParam<CompactionSettings::Relax> {};

TEST_P(CompactionResume, ContinuesBitForBitFromACheckpoint) {
  const Case s(GetParam());
  World reference = s.world();
  const CompactionResult full = compact_isotropic(reference, s.settings);
  ASSERT_TRUE(full.reached);
  ASSERT_GT(full.relax_steps, 100);
  // in the approach, and half-way through the relaxation
  for (const long at : {full.gas_steps + full.approach_steps / 2, full.gas_steps + full.approach_steps + full.relax_steps / 2}) {
    std::stringstream checkpoint;
    {
      World w = s.world();
      IsotropicCompaction c(w, s.settings);
      while (!c.finished() && c.steps() < at) c.advance();
      ASSERT_EQ(c.steps(), at);
      c.save(checkpoint);
      w.save(checkpoint);
    }  // the first run ends here, as a killed process would
    World w = s.world();
    IsotropicCompaction c(w, s.settings);
    c.load(checkpoint);
    w.load(checkpoint);
    while (!c.finished()) c.advance();
    const CompactionResult r = c.finish();
    EXPECT_TRUE(r.reached);
    EXPECT_EQ(r.steps, full.steps) << "checkpoint at step " << at;
    EXPECT_EQ(r.gas_steps, full.gas_steps);
    EXPECT_EQ(r.approach_steps, full.approach_steps);
    EXPECT_EQ(r.relax_steps, full.relax_steps);
    EXPECT_EQ(r.restrains, full.restrains);
    EXPECT_EQ(std::memcmp(&r.mean_stress, &full.mean_stress, sizeof(double)), 0);
    expect_same_grains(reference, w);
  }
}

TEST(CompactionCheckpoint, RefusesATruncatedOne) {
  const Case s(CompactionSettings::Relax::restrain);
  World w = s.world();
  IsotropicCompaction c(w, s.settings);
  std::stringstream saved;
  c.save(saved);
  std::stringstream truncated(saved.str().substr(0, saved.str().size() / 2));
  IsotropicCompaction d(w, s.settings);
  EXPECT_THROW(d.load(truncated), std::runtime_error);
}

INSTANTIATE_TEST_SUITE_P(Relax, CompactionResume, ::testing::Values(CompactionSettings::Relax::restrain, CompactionSettings::Relax::enthalpy),
                         [](const auto& info) { return std::string(CompactionSettings::name(info.param)); });
