// Exact identities of the DEM: energy of elastic frictionless collisions, linear and angular
// momentum with friction, periodic images against explicit copies, the neighbour list against all
// pairs, and the Thornton-Randall path against Mindlin's closed-form loading and unloading curves.
#include <cmath>
#include <cstring>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <omp.h>

#include "core/neighbor_pairs.hpp"
#include "dem/thornton_randall_tangential.hpp"
#include "dem/world.hpp"

using namespace shearperm::dem;

namespace {

Material glass(double friction = 0, double damping = 0) { return {"glass", 2.0e10, 0.2, 2800, friction, damping}; }

/// n spheres of radius 1-1.5 mm at random in a 12 mm box, random velocities, no initial overlap.
Particles gas(int n, unsigned seed, double speed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Particles p;
  while (static_cast<int>(p.size()) < n) {
    const double r = 1e-3 * (1 + 0.5 * u(rng));
    const Vec3 x(12e-3 * u(rng), 12e-3 * u(rng), 12e-3 * u(rng));
    bool free = true;
    for (std::size_t k = 0; k < p.size(); ++k) free = free && (p.position[k] - x).norm() > p.radius[k] + r;
    if (!free) continue;
    p.add(x, r, 0, 2800);
    p.velocity.back() = speed * Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
  }
  return p;
}

PeriodicBox periodic_cube(double l) { return PeriodicBox::periodic_cube(l); }

/// Two 1 mm glass grains on the x axis, the second at `x1`, the first moving at `v0`.
Particles two_grains(double x1, const Vec3& v0) {
  Particles p;
  p.add(Vec3(0, 0, 0), 1e-3, 0, 2800);
  p.add(Vec3(x1, 0, 0), 1e-3, 0, 2800);
  p.velocity[0] = v0;
  return p;
}

}  // namespace

TEST(Conservation, ElasticFrictionlessCollisionsKeepTheEnergy) {
  // a periodic gas of 40 spheres colliding: between collisions (no contact open, so no O(dt²)
  // elastic-energy phase error) the kinetic energy is the initial one
  Settings s;
  s.safety = 0.0125;
  World w(gas(20, 3, 2.0), {glass()}, {}, periodic_cube(12e-3), s);
  const double e0 = w.energy().initial;
  for (int k = 0; k < 20000 && (k < 5000 || w.touching() > 0); ++k) w.step();
  ASSERT_EQ(w.touching(), 0u);
  const Energy e = w.energy();
  EXPECT_GT(w.contact_records().size(), 5u);  // collisions did happen
  EXPECT_LT(std::abs(e.kinetic - e0) / e0, 1e-4) << e.kinetic << " vs " << e0;
}

TEST(Conservation, MomentumIsConservedWithFrictionAndDamping) {
  // a periodic gas with friction and contact viscosity: momentum exact; the energy balance
  // (kinetic + elastic + dissipated = initial) closes to the time-stepping error, which falls
  // with the step
  double balance_error[2];
  for (int run = 0; run < 2; ++run) {
    Settings s;
    s.safety = run == 0 ? 0.1 : 0.05;
    World w(gas(30, 5, 3.0), {glass(0.5, 0.3)}, {}, periodic_cube(12e-3), s);
    const auto momentum = [&w] {
      Vec3 m = Vec3::Zero();
      for (std::size_t i = 0; i < w.particles().size(); ++i) m += w.particles().mass[i] * w.particles().velocity[i];
      return m;
    };
    const Vec3 m0 = momentum();
    double scale = 0;
    for (std::size_t i = 0; i < w.particles().size(); ++i) scale += w.particles().mass[i] * w.particles().velocity[i].norm();
    while (w.time() < 4e-4) w.step();
    EXPECT_GT(w.energy().friction, 0.05 * w.energy().initial);  // friction and viscosity did work
    EXPECT_GT(w.energy().viscous, 0.05 * w.energy().initial);
    EXPECT_LT((momentum() - m0).norm() / scale, 1e-12);
    balance_error[run] = std::abs(w.energy().balance()) / w.energy().initial;
  }
  EXPECT_LT(balance_error[0], 0.02);
  EXPECT_LT(balance_error[1], 0.5 * balance_error[0]) << balance_error[0] << " -> " << balance_error[1];
}

TEST(Conservation, AngularMomentumOfAnIsolatedFrictionalPair) {
  // oblique frictional collision in free space: L = Σ (x × m v + I ω) is conserved
  Particles p;
  p.add(Vec3(0, 0, 0), 1e-3, 0, 2800);
  p.add(Vec3(2.3e-3, 1.2e-3, 0.3e-3), 1.2e-3, 0, 2800);
  p.velocity[0] = Vec3(1.0, 0, 0), p.velocity[1] = Vec3(-1.0, -0.2, 0.1);
  p.angular_velocity[1] = Vec3(0, 0, 200);
  Settings s;
  s.safety = 0.05;
  World w(p, {glass(0.5, 0.0)}, {}, PeriodicBox{}, s);
  const auto angular = [&w] {
    Vec3 l = Vec3::Zero();
    const Particles& q = w.particles();
    for (std::size_t i = 0; i < q.size(); ++i)
      l += q.position[i].cross(q.mass[i] * w.synchronized_velocity(i)) + q.inertia[i] * w.synchronized_angular_velocity(i);
    return l;
  };
  const Vec3 l0 = angular();
  bool touched = false;
  for (int k = 0; k < 100000 && !(touched && w.touching() == 0); ++k) w.step(), touched = touched || w.touching() > 0;
  ASSERT_EQ(w.contact_records().size(), 1u);
  EXPECT_LT((angular() - l0).norm() / l0.norm(), 1e-6);
}

TEST(Conservation, PeriodicImageGivesTheForcesOfAnExplicitCopy) {
  // a pair touching across the x boundary of a periodic box, and the same pair side by side in
  // open space: identical forces and torques
  const double l = 10e-3;
  Particles across;
  across.add(Vec3(0.5e-3, 5e-3, 5e-3), 1e-3, 0, 2800);
  across.add(Vec3(l - 1.45e-3, 5.4e-3, 5e-3), 1e-3, 0, 2800);
  across.velocity[0] = Vec3(-0.3, 0.1, 0), across.velocity[1] = Vec3(0.3, 0, 0.2);
  Particles explicit_copy = across;
  explicit_copy.position[1].x() -= l;
  PeriodicBox box = periodic_cube(l);
  Settings s;
  s.safety = 0.1;
  World a(across, {glass(0.5, 0.1)}, {}, box, s), b(explicit_copy, {glass(0.5, 0.1)}, {}, PeriodicBox{}, s);
  int touching_steps = 0;
  for (int k = 0; k < 200; ++k) {
    a.step(), b.step();
    touching_steps += a.touching() > 0;
    for (std::size_t i = 0; i < 2; ++i) {
      ASSERT_LT((a.particles().force[i] - b.particles().force[i]).norm(), 1e-9 * b.particles().force[i].norm() + 1e-15) << k;
      ASSERT_LT((a.particles().torque[i] - b.particles().torque[i]).norm(), 1e-9 * b.particles().torque[i].norm() + 1e-18) << k;
    }
  }
  EXPECT_GT(touching_steps, 20);
}

TEST(NeighbourList, FindsEveryPairThatBruteForceFinds) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (const bool periodic : {false, true}) {
    std::vector<Vec3> x;
    std::vector<double> r;
    for (int k = 0; k < 400; ++k) x.emplace_back(10e-3 * u(rng), 10e-3 * u(rng), 10e-3 * u(rng)), r.push_back(0.3e-3 + 0.4e-3 * u(rng));
    PeriodicBox box = periodic_cube(10e-3);
    if (!periodic) box.periodic = {false, false, false};
    const double skin = 0.1e-3;
    const auto pairs = build_pairs(x, r, box, skin);
    std::vector<PairIndex> brute;
    for (int i = 0; i < 400; ++i)
      for (int j = i + 1; j < 400; ++j)
        if (box.minimum_image(x[j] - x[i]).norm() < r[i] + r[j] + skin) brute.push_back({i, j});
    EXPECT_EQ(pairs, brute) << (periodic ? "periodic" : "open");
    EXPECT_GT(brute.size(), 100u);
  }
}

TEST(ThorntonRandall, VirginLoadingFollowsMindlinsCurve) {
  // constant N: T = μN [1 - (1 - δ_t/δ_s)^{3/2}], δ_s = 3μN / (2 k_s) with k_s = 8G*a (Mindlin 1949)
  const double mu = 0.5, normal = 10.0, k_s = 1e6, delta_s = 1.5 * mu * normal / k_s;
  ThorntonRandallState st;
  st.previous_normal = normal;
  Vec3 f = Vec3::Zero();
  const int n = 20000;
  const Vec3 ds(-0.9 * delta_s / n, 0, 0);  // body i moves in -x: the force on i grows in +x
  for (int k = 0; k < n; ++k) f = thornton_randall_trial(f, ds, k_s, mu, normal, st);
  const double exact = mu * normal * (1 - std::pow(1 - 0.9, 1.5));
  EXPECT_NEAR(f.x() / exact, 1, 2e-3);
  EXPECT_EQ(st.branch, TangentialBranch::virgin);
}

TEST(ThorntonRandall, UnloadingIsMasingsDoubledCurve) {
  // after loading to T* at displacement δ*, unloading by Δ follows T = T* - 2μN[1 - (1 - Δ/(2δ_s))^{3/2}]
  const double mu = 0.5, normal = 10.0, k_s = 1e6, delta_s = 1.5 * mu * normal / k_s;
  ThorntonRandallState st;
  st.previous_normal = normal;
  Vec3 f = Vec3::Zero();
  const int n = 20000;
  for (int k = 0; k < n; ++k) f = thornton_randall_trial(f, Vec3(-0.6 * delta_s / n, 0, 0), k_s, mu, normal, st);
  const double t_star = f.x();
  for (int k = 0; k < n; ++k) f = thornton_randall_trial(f, Vec3(0.5 * delta_s / n, 0, 0), k_s, mu, normal, st);
  EXPECT_EQ(st.branch, TangentialBranch::unloading);
  const double exact = t_star - 2 * mu * normal * (1 - std::pow(1 - 0.5 / 2, 1.5));
  EXPECT_NEAR(f.x(), exact, 2e-3 * mu * normal);
  // reloading back to the turning point rejoins the virgin curve
  for (int k = 0; k < n; ++k) f = thornton_randall_trial(f, Vec3(-0.55 * delta_s / n, 0, 0), k_s, mu, normal, st);
  EXPECT_EQ(st.branch, TangentialBranch::virgin);
  EXPECT_NEAR(f.x() / (mu * normal * (1 - std::pow(1 - 0.65, 1.5))), 1, 5e-3);
}

TEST(Stability, EnergyCreatedFromNothingStopsTheRunNamingTheCause) {
  // an unstable step creates energy that no driver supplied; here a grain is moved into a deep
  // overlap behind the integrator's back, which the balance must catch the same way
  Settings s;
  World w(two_grains(2.2e-3, Vec3(0.1, 0, 0)), {glass()}, {}, PeriodicBox{}, s);
  for (int k = 0; k < 10; ++k) w.step();
  EXPECT_NO_THROW(w.check_stability());
  w.particles().position[1] = Vec3(1.8e-3, 0, 0);
  w.step();
  try {
    w.check_stability();
    ADD_FAILURE() << "a broken energy balance was not detected";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("energy balance"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("lower dt"), std::string::npos) << e.what();
  }
  w.particles().velocity[0] = Vec3(std::nan(""), 0, 0);
  EXPECT_THROW(w.check_stability(), std::runtime_error);
}

// A damaged checkpoint (World::load) is refused with std::runtime_error, which the command line
// reports as one line, exit 2: a huge length written at any offset of a saved state must not become
// an allocation (libFuzzer found one that asked for 100 GB) or a crash. The state is restored bit for
// bit from the undamaged copy.
TEST(SavedState, DamagedLengthsAreRefusedWithoutAllocating) {
  const Particles p = two_grains(1.99e-3, Vec3(0.1, 0.02, 0));  // in contact: the state holds its history
  Settings s;
  s.dt = 1e-8;
  const Material frictional = glass(0.5, 0.12);
  World w(p, {frictional}, {}, PeriodicBox{}, s);
  for (int k = 0; k < 100; ++k) w.step();
  std::ostringstream saved;
  w.save(saved);
  const std::string state = saved.str();
  for (std::size_t at = 0; at + 8 <= state.size(); ++at) {
    std::string damaged = state;
    const std::uint64_t huge = std::uint64_t{1} << 33;  // under the old 2^34 plausibility cap, 200 GB of Vec3
    std::memcpy(damaged.data() + at, &huge, sizeof huge);
    World fresh(p, {frictional}, {}, PeriodicBox{}, s);
    std::istringstream in(damaged);
    try {
      fresh.load(in);  // a damaged value that is not a length may load: fine
    } catch (const std::runtime_error&) {
    }
  }
  World restored(p, {frictional}, {}, PeriodicBox{}, s);
  std::istringstream in(state);
  restored.load(in);
  w.step(), restored.step();
  EXPECT_EQ(w.particles().position[0], restored.particles().position[0]);
  EXPECT_EQ(w.particles().force[1], restored.particles().force[1]);
}

namespace {

/// 13³ grains of radius 0.45-0.5 mm on a 1.05 mm lattice in a periodic cube, random velocities:
/// above World's threading threshold, so that the force loop is split over threads.
Particles lattice_gas(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Particles p;
  for (int z = 0; z < 13; ++z)
    for (int y = 0; y < 13; ++y)
      for (int x = 0; x < 13; ++x) {
        p.add(1.05e-3 * Vec3(x + 0.5, y + 0.5, z + 0.5), 0.45e-3 + 0.05e-3 * u(rng), 0, 2800);
        p.velocity.back() = 2.0 * Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
      }
  return p;
}

/// The lattice gas compressed by the periodic cell for `steps` steps with a Verlet skin of `skin`.
World compressed_gas(double skin, int threads, int steps) {
  omp_set_num_threads(threads);
  Settings s;
  s.skin = skin;
  World w(lattice_gas(5), {glass(0.5, 0.1)}, {}, periodic_cube(13 * 1.05e-3), s);
  w.set_box_strain_rate(Vec3::Constant(-3000.0));
  for (int k = 0; k < steps; ++k) w.step();
  return w;
}

}  // namespace

TEST(NeighbourList, ThreadedSearchEqualsBruteForce) {
  const Particles p = lattice_gas(3);
  const PeriodicBox box = periodic_cube(13 * 1.05e-3);
  const double skin = 0.2e-3;
  std::vector<PairIndex> brute;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      if (box.minimum_image(p.position[j] - p.position[i]).norm() < p.radius[i] + p.radius[j] + skin)
        brute.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(j)});
  ASSERT_GE(p.size(), static_cast<std::size_t>(shearperm::kParallelPairsMin));
  for (const int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    EXPECT_EQ(build_pairs(p.position, p.radius, box, skin), brute) << threads << " threads";
  }
  EXPECT_GE(brute.size(), 3 * p.size());  // at least the lattice's face neighbours
}

TEST(NeighbourList, SkinAndRebuildsLeaveTheTrajectoryBitForBit) {
  // the force loop splits the pairs over threads by their first particle, so the listed pairs that
  // do not touch (more with a wider skin, and changing at every rebuild) change neither which
  // thread sums a contact nor the order: a skin four times as wide gives the same bits, at 1 and 2
  // threads (the spatial sort does not depend on the skin either)
  const int max_threads = omp_get_max_threads();
  for (const int threads : {1, 2}) {
    const World narrow = compressed_gas(0.05e-3, threads, 600), wide = compressed_gas(0.2e-3, threads, 600);
    for (std::size_t g = 0; g < narrow.particles().size(); ++g) {  // g: the grain as given
      const std::size_t a = narrow.index_of(g), b = wide.index_of(g);
      ASSERT_EQ(narrow.particles().position[a], wide.particles().position[b]) << "grain " << g << ", " << threads << " threads";
      ASSERT_EQ(narrow.particles().angular_velocity[a], wide.particles().angular_velocity[b]) << "grain " << g;
    }
    EXPECT_EQ(narrow.energy().elastic, wide.energy().elastic);
    EXPECT_EQ(narrow.energy().external_work, wide.energy().external_work);
    EXPECT_GT(narrow.touching(), narrow.particles().size());  // compressed into a contact network
  }
  omp_set_num_threads(max_threads);
}
