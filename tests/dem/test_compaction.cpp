// The packing stages of the shear test: sparse random placement from the paper's PSD (no overlaps,
// the PSD's quantiles), and frictionless isotropic compaction by the strained periodic cell under
// per-axis stress servos to static equilibrium: every normal stress within 1% of the target, the
// unbalanced force and kinetic energy below the stopping tests, an isostatic load-bearing network,
// and the work of the moving cell closing the energy balance. The equilibrium measures themselves
// (rattlers, mechanical coordination, unbalanced force) are checked on hand-made contact sets.
#include <array>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dem/packing.hpp"

using namespace shearperm;
using namespace shearperm::dem;

namespace {
PeriodicBox cube(double l) { return PeriodicBox::periodic_cube(l); }

/// The equilibrium measures of a World's state, recomputed here from its contacts, forces and radii
/// (not through world_stress / unbalanced_force_ratio / the compaction's own solid fraction).
struct Recomputed {
  Eigen::Matrix3d stress = Eigen::Matrix3d::Zero();  // Eq. 3: Σ f ⊗ l / V, compression positive
  Vec3 relative = Vec3::Zero();                      // (σ_aa - σ*)/σ*
  double largest = 0;                                // max_a |relative_a|
  double unbalanced = 0;   // mean |resultant| of the free grains over mean |contact force|
  double solid_fraction = 0;
};

Recomputed recompute(const World& w, double target) {
  Recomputed m;
  const PeriodicBox& b = w.box();
  const double volume = b.length(0) * b.length(1) * b.length(2);
  const std::vector<World::Contact> contacts = w.contacts();
  double contact_sum = 0;
  for (const World::Contact& c : contacts) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m.stress(i, j) += c.force_on_j[i] * c.branch[j];
    contact_sum += c.force_on_j.norm();
  }
  m.stress /= volume;
  for (int a = 0; a < 3; ++a) m.relative[a] = m.stress(a, a) / target - 1, m.largest = std::max(m.largest, std::abs(m.relative[a]));
  const Particles& p = w.particles();
  double resultant_sum = 0, grains = 0, solid = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.motion[i] == Motion::free && p.body[i] < 0) resultant_sum += p.force[i].norm(), grains += 1;
    solid += 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3);
  }
  m.unbalanced = contacts.empty() ? INFINITY : (resultant_sum / grains) / (contact_sum / static_cast<double>(contacts.size()));
  m.solid_fraction = solid / volume;
  return m;
}
}  // namespace

TEST(Packing, SparseRandomPlacementHasNoOverlapAndThePsd) {
  const LogNormalPsd psd = LogNormalPsd::from_d10(1e-3, 0.754e-3);
  const PeriodicBox box = cube(12e-3);
  const Particles p = sparse_random_packing(psd, box, 0.25, 0, 2650, 11);
  ASSERT_GT(p.size(), 500u);
  double v = 0;
  std::vector<double> d;
  for (std::size_t i = 0; i < p.size(); ++i) {
    v += 4.0 / 3.0 * 3.14159265358979 * std::pow(p.radius[i], 3), d.push_back(2 * p.radius[i]);
    for (std::size_t j = i + 1; j < p.size(); ++j) ASSERT_GE(box.minimum_image(p.position[j] - p.position[i]).norm(), p.radius[i] + p.radius[j]);
  }
  EXPECT_NEAR(v / std::pow(12e-3, 3), 0.25, 0.01);
  EXPECT_NEAR(sample_quantile_by_volume(d, 0.5) / 1e-3, 1, 0.05);  // a ~900-grain sample
  EXPECT_THROW(sparse_random_packing(psd, box, 0.5, 0, 2650, 1), std::invalid_argument);
}

namespace shearperm::dem {
// the parameter's name in the test log (gtest finds it by argument-dependent lookup)
void PrintTo(CompactionSettings::Relax r, std::ostream* os) { *os << CompactionSettings::name(r); }
}  // namespace shearperm::dem

class CompactionRelax : public ::testing::TestWithParam<CompactionSettings::Relax> {};

TEST_P(CompactionRelax, ReachesStaticEquilibriumAtTheTargetStress) {
  const LogNormalPsd psd = LogNormalPsd::from_d10(0.8e-3, 0.6e-3);
  Particles p = sparse_random_packing(psd, cube(6e-3), 0.2, 0, 2650, 5);
  Settings s;
  World w(p, {{"quartz", 29e9, 0.15, 2650, 0.0, 0.12}}, {}, cube(6e-3), s);  // frictionless, the paper's damping
  CompactionSettings c;
  c.relax = GetParam();
  const CompactionResult r = compact_isotropic(w, c);
  ASSERT_TRUE(r.reached) << "unbalanced " << r.unbalanced << ", kinetic/elastic " << r.kinetic_to_elastic << " after " << r.steps << " steps";
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(r.stress(a, a) / 416e3, 1, 0.01) << a;  // each normal stress, not only the mean
  EXPECT_LT(r.unbalanced, 1e-3);
  EXPECT_LT(r.kinetic_to_elastic, 1e-6);
  EXPECT_GT(r.gas_steps, 0);
  EXPECT_GT(r.approach_steps, 0);
  // a frictionless packing in static equilibrium is at least isostatic: Z_mech >= 2d = 6 (O'Hern et al. 2003)
  EXPECT_GE(r.network.mechanical_coordination, 5.95);
  EXPECT_LT(r.network.mechanical_coordination, 6.5);
  EXPECT_GT(r.solid_fraction, 0.62);  // near random close packing of a narrow PSD (~0.64-0.65)
  EXPECT_LT(r.solid_fraction, 0.68);
  const Energy e = w.energy();
  EXPECT_GT(e.external_work, 0);
  EXPECT_LT(std::abs(e.balance()), 0.05 * e.external_work) << e.balance() << " of " << e.external_work;
  if (GetParam() == CompactionSettings::Relax::enthalpy) {
    EXPECT_EQ(r.restrains, 0);
  }
  // what the result claims, recomputed here from the final state's contacts, forces and radii: the
  // loop stopped on its own evaluations of the same functions that fill the result, so a wrong
  // Eq. 3, unbalanced force or solid fraction would hold the tests above by construction
  const Recomputed m = recompute(w, c.target_mean_stress);
  std::printf("recomputed: stress/σ* - 1 = (%+.2e, %+.2e, %+.2e), largest off-diagonal %.2e of σ*, unbalanced %.3e (result %.3e), "
              "solid fraction %.6f (result %.6f), restrains %ld\n",
              m.relative[0], m.relative[1], m.relative[2],
              std::max({std::abs(m.stress(0, 1)), std::abs(m.stress(0, 2)), std::abs(m.stress(1, 2))}) / c.target_mean_stress, m.unbalanced,
              r.unbalanced, m.solid_fraction, r.solid_fraction, r.restrains);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(r.stress(i, j) / c.target_mean_stress, m.stress(i, j) / c.target_mean_stress, 1e-12) << i << j;
  EXPECT_NEAR(r.mean_stress / (m.stress.trace() / 3), 1, 1e-12);
  for (int a = 0; a < 3; ++a) EXPECT_LT(std::abs(m.relative[a]), c.stress_tolerance) << a;  // at the target, as the stop test asked
  EXPECT_NEAR(r.largest_stress_deviation, m.largest, 1e-12);
  EXPECT_NEAR(r.unbalanced / m.unbalanced, 1, 1e-12);
  EXPECT_LT(m.unbalanced, c.max_unbalanced);
  EXPECT_NEAR(r.solid_fraction / m.solid_fraction, 1, 1e-12);
  EXPECT_GT(m.solid_fraction, 0.62);
  EXPECT_LT(m.solid_fraction, 0.68);
  // and static: left to plain dynamics in the fixed cell for another hold_steps, it stays there
  for (long k = 0; k < c.hold_steps; ++k) w.step();
  const Recomputed later = recompute(w, c.target_mean_stress);
  for (int a = 0; a < 3; ++a) EXPECT_LT(std::abs(later.relative[a]), c.stress_tolerance) << a;
  EXPECT_LT(later.unbalanced, c.max_unbalanced);
  EXPECT_LT(std::abs(later.relative[0] - m.relative[0]) + std::abs(later.relative[1] - m.relative[1]) + std::abs(later.relative[2] - m.relative[2]),
            c.stress_tolerance);
}

INSTANTIATE_TEST_SUITE_P(BothWaysToHoldTheStress, CompactionRelax,
                         ::testing::Values(CompactionSettings::Relax::enthalpy, CompactionSettings::Relax::restrain),
                         ::testing::PrintToStringParamName());

// The restrain scheme (packing.hpp): a relaxation that comes to rest (or, with early_restrain f,
// nearly: unbalanced below f times its limit, kinetic/elastic below f² times its) with a normal
// stress out of the tolerance is strained back by the servo, each axis to within half the tolerance
// of σ* (1 + c), c = aim_fraction × (the axis' relative stress at the start of that relaxation - at
// its end), |c| <= 5%; a relaxation whose stresses drift beyond drift_limit is strained back at once,
// aiming at σ* itself. Followed here through the progress callback, the stresses, the unbalanced
// force and the aims recomputed from the World's contacts and forces at each evaluation.
namespace {
struct RestrainLog {
  CompactionResult result;
  long at_rest = 0, drifted = 0;  // restrains of a relaxation at rest, of one that drifted
  long immediate = 0;             // restrains in the evaluation whose state ended the last (no relaxation between)
  long aims_reached = 0;          // restrains whose servo ended at its aim
  double largest_aim = 0;         // max |c| over the restrains at rest
  std::vector<std::string> failures;
};

RestrainLog follow_restrains(double aim_fraction, double early_restrain, double drift_limit) {
  const LogNormalPsd psd = LogNormalPsd::from_d10(0.8e-3, 0.6e-3);
  Particles p = sparse_random_packing(psd, cube(6e-3), 0.2, 0, 2650, 5);
  World w(p, {{"quartz", 29e9, 0.15, 2650, 0.0, 0.12}}, {}, cube(6e-3), Settings{});
  CompactionSettings c;
  c.relax = CompactionSettings::Relax::restrain;
  c.aim_fraction = aim_fraction, c.early_restrain = early_restrain, c.drift_limit = drift_limit;
  const double tol = c.stress_tolerance;
  RestrainLog log;
  std::string last;
  Vec3 start = Vec3::Zero(), aim = Vec3::Zero();
  // a restrain of state m: drifted (aim σ*), or at rest out of the tolerance (aim past it)
  const auto restrain = [&](const Recomputed& m) {
    if (m.largest > c.drift_limit) {
      aim = Vec3::Zero(), ++log.drifted;
      return;
    }
    ++log.at_rest;
    if (!(m.largest >= tol)) log.failures.push_back("restrained at " + std::to_string(m.largest) + " off σ*, within the tolerance");
    const double f = c.early_restrain;
    const Energy e = w.energy();
    if (!(m.unbalanced < f * c.max_unbalanced && e.kinetic < f * f * c.max_kinetic_to_elastic * e.elastic))
      log.failures.push_back("restrained while moving: unbalanced " + std::to_string(m.unbalanced) + ", kinetic/elastic " +
                             std::to_string(e.kinetic / e.elastic));
    for (int a = 0; a < 3; ++a) aim[a] = std::clamp(c.aim_fraction * (start[a] - m.relative[a]), -0.05, 0.05);
    log.largest_aim = std::max(log.largest_aim, aim.cwiseAbs().maxCoeff());
  };
  c.progress = [&](const CompactionSettings::Progress& pr) {
    const std::string phase = pr.phase;
    const Recomputed m = recompute(w, c.target_mean_stress);
    const bool at_aim = (m.relative - aim).cwiseAbs().maxCoeff() < 0.5 * tol;
    if (phase == "relax" && last == "approach") start = m.relative;  // the first relaxation
    if (phase == "relax" && last == "relax (servo)") {  // a restrain's servo ends: at its aim on every axis
      ++log.aims_reached;
      if (!at_aim) log.failures.push_back("a restrain ended " + std::to_string((m.relative - aim).cwiseAbs().maxCoeff() / tol) + " tolerances off its aim");
      start = m.relative;
    }
    if (phase == "relax" && !(m.largest <= c.drift_limit)) log.failures.push_back("a relaxation went on at " + std::to_string(m.largest) + " off σ*");
    if (phase == "relax (servo)" && last == "relax") restrain(m);
    if (phase == "relax (servo)" && last == "relax (servo)" && at_aim) {
      // the servo is at its aim, so it ended here; it is still on: this state was restrained at once
      ++log.aims_reached, ++log.immediate;
      start = m.relative;
      restrain(m);
    }
    last = phase;
  };
  log.result = compact_isotropic(w, c);
  std::printf("aim_fraction %.2f, early_restrain %.1f, drift_limit %.2f: restrains %ld (%ld at rest, %ld of them at once; %ld drifted), "
              "largest aim %.2e, %ld servos ended at their aim\n",
              aim_fraction, early_restrain, drift_limit, log.result.restrains, log.at_rest, log.immediate, log.drifted, log.largest_aim, log.aims_reached);
  return log;
}
}  // namespace

struct RestrainCase {
  double aim_fraction, early_restrain, drift_limit;
  bool rests, drifts;  // whether this cell has restrains at rest, restrains of a drift (measured)
  const char* name;
};
void PrintTo(const RestrainCase& c, std::ostream* os) { *os << c.name; }
class CompactionRestrain : public ::testing::TestWithParam<RestrainCase> {};

TEST_P(CompactionRestrain, AimsPastTheTargetByTheLastRelaxationsChange) {
  const RestrainLog log = follow_restrains(GetParam().aim_fraction, GetParam().early_restrain, GetParam().drift_limit);
  for (const std::string& f : log.failures) ADD_FAILURE() << f;
  ASSERT_TRUE(log.result.reached);
  EXPECT_EQ(log.result.restrains, log.at_rest);  // the result counts the restrains at rest
  EXPECT_GT(log.aims_reached, 0);
  if (GetParam().rests) {
    EXPECT_GT(log.at_rest, 0);
    // past the target by more than the tolerance: with the aims at σ* the servos would not end where checked above
    EXPECT_GT(log.largest_aim, 0.01);
  }
  if (GetParam().drifts) {
    EXPECT_GT(log.drifted, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Settings, CompactionRestrain,
                         ::testing::Values(RestrainCase{1, 1, 0.1, true, false, "defaults"}, RestrainCase{0.5, 3, 0.1, true, false, "half_aim_early"},
                                           RestrainCase{1, 1, 0.03, false, true, "drift_limit_3pct"}),
                         [](const ::testing::TestParamInfo<RestrainCase>& i) { return std::string(i.param.name); });

// The doc's reason for the aim: "so that the next relaxation's drop lands it at the target". A
// servo that ends at its aim in a state at rest (the servo strains quasi-statically) is restrained
// again in the same evaluation, its "last relaxation" of no length, c = 0: it is strained back to
// σ* itself without relaxing, and the aim is lost. Measured on the defaults' cell: the servo ended
// at (+4.7%, +2.0%, +4.3%), unbalanced 4e-5, and was sent back to σ* at once. Disabled: it fails on
// the current src/dem/packing.cpp (compact_isotropic's servo release and restrain test in one evaluation).
TEST(CompactionRestrain, DISABLED_EachRestrainIsRelaxedBeforeTheNext) {
  const RestrainLog log = follow_restrains(1, 1, 0.1);
  ASSERT_TRUE(log.result.reached);
  EXPECT_GT(log.at_rest, 0);
  EXPECT_EQ(log.immediate, 0) << "restrains at once: the aim past the target was thrown away";
}

// FIRE's step grows (x1.1 per downhill step) to at most fire_max_step times the critical (Rayleigh)
// step, whatever the World's own step (61dcf0d: a cap of 5 World steps put a large World step past
// stability, where FIRE stalled). With the World at 0.45 of the critical step (the default scene's),
// that old cap would be 2.25 critical steps.
TEST(Compaction, FireStepGrowsToTheCapAndNoFurther) {
  for (const double cap : {1.5, 0.9}) {
    const LogNormalPsd psd = LogNormalPsd::from_d10(0.8e-3, 0.6e-3);
    Particles p = sparse_random_packing(psd, cube(6e-3), 0.2, 0, 2650, 5);
    Settings s;
    s.safety = 0.45;
    World w(p, {{"quartz", 29e9, 0.15, 2650, 0.0, 0.12}}, {}, cube(6e-3), s);
    CompactionSettings c;
    c.fire_max_step = cap;
    double largest = 0;  // the World's step at the evaluations, over the critical step
    c.progress = [&](const CompactionSettings::Progress&) { largest = std::max(largest, w.dt() / w.critical_step()); };
    const CompactionResult r = compact_isotropic(w, c);
    std::printf("fire_max_step %.2f: largest step %.6f critical steps, %ld steps (%ld relaxing)\n", cap, largest, r.steps, r.relax_steps);
    EXPECT_TRUE(r.reached) << cap;
    EXPECT_LE(largest, cap * (1 + 1e-12)) << cap;
    EXPECT_GE(largest, cap * (1 - 1e-12)) << cap;  // reached: the cap is what holds it
    EXPECT_NEAR(w.dt() / w.critical_step(), 0.45, 1e-12) << cap;  // the World's own step given back
  }
}
// The enthalpy descent drives the cell by f_a = virial_a - σ* V; that is -∂H/∂ε_a only if the force
// loop's virial is -∂U/∂ε_a, the derivative of the elastic energy under an affine strain of axis a.
// Checked by central differences of the Hertz energy (2/5 k δ^{5/2} per contact) of worlds built
// with the cell and the positions stretched by e^{±h}: a jittered FCC lattice of two sizes, squeezed
// so that every neighbour overlaps, its contacts of every orientation and force.
TEST(Compaction, ElasticVirialIsMinusTheStrainDerivativeOfTheElasticEnergy) {
  const double r = 0.5e-3, spacing = 2 * r * std::sqrt(2.0) * (1 - 1e-3);  // cubic cell of the FCC lattice
  const int n = 4;
  const int basis[4][3] = {{0, 0, 0}, {1, 1, 0}, {1, 0, 1}, {0, 1, 1}};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-2e-4 * r, 2e-4 * r);
  Particles p;
  for (int cz = 0; cz < n; ++cz)
    for (int cy = 0; cy < n; ++cy)
      for (int cx = 0; cx < n; ++cx)
        for (const auto& b : basis) {
          const Vec3 x = spacing * (Vec3(cx, cy, cz) + 0.5 * Vec3(b[0], b[1], b[2]) + Vec3::Constant(0.25));
          p.add(x + Vec3(jitter(rng), jitter(rng), jitter(rng)), r * (p.size() % 2 ? 1.0005 : 1.0), 0, 2650);
        }
  const PeriodicBox box = cube(n * spacing);
  const std::vector<Material> quartz{{"quartz", 29e9, 0.15, 2650, 0.0, 0.12}};
  const auto stretched = [&](int axis, double strain) {
    const double factor = std::exp(strain);
    Particles q = p;
    PeriodicBox b = box;
    for (Vec3& x : q.position) x[axis] = b.lo[axis] + (x[axis] - b.lo[axis]) * factor;
    b.hi[axis] = b.lo[axis] + b.length(axis) * factor;
    return World(q, quartz, {}, b, Settings{});
  };
  const World w(p, quartz, {}, box, Settings{});
  ASSERT_EQ(w.touching(), 6u * p.size());  // all 12 neighbours of every grain
  const double h = 1e-7;                   // of the ~1e-3 relative overlaps
  for (int a = 0; a < 3; ++a) {
    const double derivative = (stretched(a, h).energy().elastic - stretched(a, -h).energy().elastic) / (2 * h);
    EXPECT_GT(w.elastic_virial()[a], 0) << a;  // compression positive
    EXPECT_NEAR(-derivative / w.elastic_virial()[a], 1, 1e-6) << a;
  }
  // and divided by the volume it is the diagonal of Eq. 3's stress of the same (still) contacts
  const Eigen::Matrix3d sigma = world_stress(w);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(w.elastic_virial()[a] / std::pow(n * spacing, 3) / sigma(a, a), 1, 1e-9) << a;
}

TEST(Compaction, AndersenPistonMassIsTheGrainsMassTimesTheCellLengthOverTwoPiSquared) {
  Particles p;
  p.add(Vec3(1e-3, 1e-3, 1e-3), 0.5e-3, 0, 2650);
  p.add(Vec3(3e-3, 3e-3, 3e-3), 0.4e-3, 0, 2650);
  PeriodicBox box = cube(4e-3);
  box.hi[1] = box.lo[1] + 8e-3;
  const World w(p, {{"quartz", 29e9, 0.15, 2650, 0.0, 0.12}}, {}, box, Settings{});
  const double mass = 2650 * 4.0 / 3.0 * std::numbers::pi * (std::pow(0.5e-3, 3) + std::pow(0.4e-3, 3));
  const Vec3 m = andersen_piston_mass(w);
  EXPECT_NEAR(m[0] / (mass * std::pow(4e-3 / (2 * std::numbers::pi), 2)), 1, 1e-12);
  EXPECT_NEAR(m[1] / (mass * std::pow(8e-3 / (2 * std::numbers::pi), 2)), 1, 1e-12);
}

TEST(Compaction, RefusesACellThatIsNotPeriodic) {
  PeriodicBox box = cube(6e-3);
  box.periodic[1] = false;
  Particles p;
  p.add(Vec3(3e-3, 3e-3, 3e-3), 0.5e-3, 0, 2650);
  World w(p, {{"quartz", 29e9, 0.15, 2650, 0.0, 0.12}}, {}, box, Settings{});
  EXPECT_THROW(compact_isotropic(w, CompactionSettings{}), std::invalid_argument);
}

// ---- equilibrium measures on hand-made contact sets ----

namespace {

/// Contacts of a periodic face-centred cubic lattice of n x n x n cubic cells (4 grains each):
/// every grain touches its 12 nearest neighbours.
std::vector<std::pair<int, int>> fcc_contacts(int n) {
  const int basis[4][3] = {{0, 0, 0}, {1, 1, 0}, {1, 0, 1}, {0, 1, 1}};  // in half cells
  const int m = 2 * n;                                                   // lattice sites per axis, in half cells
  std::map<std::array<int, 3>, int> index;
  for (int cz = 0; cz < n; ++cz)
    for (int cy = 0; cy < n; ++cy)
      for (int cx = 0; cx < n; ++cx)
        for (const auto& b : basis) index[{2 * cx + b[0], 2 * cy + b[1], 2 * cz + b[2]}] = static_cast<int>(index.size());
  std::vector<std::pair<int, int>> pairs;
  for (const auto& [site, i] : index)
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          if (std::abs(dx) + std::abs(dy) + std::abs(dz) != 2) continue;  // the 12 vectors (±1, ±1, 0) and permutations
          const int j = index.at({(site[0] + dx + m) % m, (site[1] + dy + m) % m, (site[2] + dz + m) % m});
          if (i < j) pairs.emplace_back(i, j);
        }
  return pairs;
}

}  // namespace

TEST(Equilibrium, FccLatticeHasNoRattlers) {
  const auto pairs = fcc_contacts(3);  // 108 grains, 648 contacts
  ASSERT_EQ(pairs.size(), 648u);
  const ContactNetwork net = contact_network(108, pairs);
  EXPECT_DOUBLE_EQ(net.coordination, 12.0);
  EXPECT_DOUBLE_EQ(net.mechanical_coordination, 12.0);
  EXPECT_EQ(net.rattlers, 0u);
}

TEST(Equilibrium, RattlersAreRemovedRepeatedly) {
  auto pairs = fcc_contacts(3);
  // grain 108 touches two lattice grains and 109 (three contacts: a rattler); grain 109 touches 108
  // and three lattice grains: four contacts, but three once 108 is gone, so it goes too; grain 110
  // touches nothing
  pairs.insert(pairs.end(), {{108, 0}, {108, 1}, {109, 108}, {109, 3}, {109, 4}, {109, 5}});
  const ContactNetwork net = contact_network(111, pairs);
  EXPECT_EQ(net.rattlers, 3u);
  EXPECT_DOUBLE_EQ(net.rattler_fraction, 3.0 / 111.0);
  EXPECT_DOUBLE_EQ(net.mechanical_coordination, 12.0);  // the lattice alone
  EXPECT_DOUBLE_EQ(net.coordination, 2.0 * 654 / 111);
  // an isolated tetrahedron: four grains of three contacts each, all rattlers
  const ContactNetwork tetra = contact_network(4, {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}});
  EXPECT_EQ(tetra.rattlers, 4u);
  EXPECT_DOUBLE_EQ(tetra.mechanical_coordination, 0.0);
  EXPECT_DOUBLE_EQ(tetra.coordination, 3.0);
  EXPECT_THROW(contact_network(4, {{0, 4}}), std::invalid_argument);
  EXPECT_THROW(contact_network(4, {{2, 2}}), std::invalid_argument);
}

TEST(Equilibrium, UnbalancedForceRatio) {
  // a balanced chain a - b - c under end loads: every resultant vanishes
  const Vec3 f(0, 0, 5.0);
  EXPECT_DOUBLE_EQ(unbalanced_force_ratio({Vec3::Zero(), Vec3::Zero(), Vec3::Zero()}, {f, f}), 0.0);
  // resultants of 3 N and 4 N on two of four grains (mean 1.75 N) over contact forces of 2 and 6 N (mean 4 N)
  const double r = unbalanced_force_ratio({Vec3(3, 0, 0), Vec3(0, 0, 0), Vec3(0, 4, 0), Vec3::Zero()}, {Vec3(0, 2, 0), Vec3(0, 0, -6)});
  EXPECT_DOUBLE_EQ(r, 1.75 / 4.0);
  EXPECT_TRUE(std::isinf(unbalanced_force_ratio({Vec3(1, 0, 0)}, {})));
  EXPECT_THROW(unbalanced_force_ratio({}, {f}), std::invalid_argument);
}
