// Chung & Ooi (2011, Granular Matter 13:643) benchmark tests 1-4 against Hertz theory and the
// rigid-body impulse solution of an oblique impact in gross sliding. Material parameters are the
// benchmark's (Table 1 as reproduced by the YADE and Kratos benchmark scripts); the analytic values
// are computed here from the formulas, never typed in:
//   δ_max = (15 m* v² / (16 E* √R*))^{2/5},  F_max = (4/3) E* √R* δ_max^{3/2},
//   t_c = 2 δ_max / v ∫_0^1 (1 - x^{5/2})^{-1/2} dx = 2.9432 δ_max / v   (Johnson 1985, Sect. 11.4).
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "dem/material.hpp"
#include "dem/restitution.hpp"
#include "dem/world.hpp"

using namespace shearperm::dem;

namespace {

Material material(const char* name, double young, double poisson, double density, double friction = 0, double damping = 0) {
  return {name, young / (2 * (1 + poisson)), poisson, density, friction, damping};
}

/// A plane a million times stiffer than the sphere: the benchmark's rigid wall.
Material rigid_wall(const Material& m) {
  Material w = m;
  w.name = "wall";
  w.shear_modulus *= 1e6;
  return w;
}

struct Hertz {
  double overlap, force, duration;
};

Hertz hertz_impact(double m_star, double e_star, double r_star, double v) {
  // ∫_0^1 (1 - x^{5/2})^{-1/2} dx = (2/5) B(2/5, 1/2)
  const double integral = 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  Hertz h;
  h.overlap = std::pow(15 * m_star * v * v / (16 * e_star * std::sqrt(r_star)), 0.4);
  h.force = 4.0 / 3.0 * e_star * std::sqrt(r_star) * std::pow(h.overlap, 1.5);
  h.duration = 2 * integral * h.overlap / v;
  return h;
}

/// Runs until every contact has ended (or the step limit) and returns the world.
World run_impact(World w, long max_steps) {
  bool touched = false;
  for (long s = 0; s < max_steps; ++s) {
    w.step();
    const bool now = w.touching() > 0;
    touched = touched || now;
    if (touched && !now) break;
  }
  return w;
}

/// Hertz's contact modulus written out here, not taken from the code's mix(): 1/E* = (1 - ν1²)/E1 +
/// (1 - ν2²)/E2 (Johnson 1985, Eq. 4.22), each E = 2G(1 + ν) recovered from the material's G.
double e_star_of(const Material& a, const Material& b) {
  const double young_a = 2 * a.shear_modulus * (1 + a.poisson), young_b = 2 * b.shear_modulus * (1 + b.poisson);
  return 1.0 / ((1 - a.poisson * a.poisson) / young_a + (1 - b.poisson * b.poisson) / young_b);
}

}  // namespace

TEST(ChungOoi, Test1TwoIdenticalSpheresMatchHertz) {
  for (const Material& m : {material("glass", 4.8e10, 0.20, 2800), material("limestone", 2.0e10, 0.25, 2500)}) {
    Particles p;
    const double r = 0.01, v = 10;
    p.add(Vec3(-r - 1e-4, 0, 0), r, 0, m.density);
    p.add(Vec3(r + 1e-4, 0, 0), r, 0, m.density);
    p.velocity[0] = Vec3(v, 0, 0), p.velocity[1] = Vec3(-v, 0, 0);
    const Hertz h = hertz_impact(0.5 * p.mass[0], e_star_of(m, m), 0.5 * r, 2 * v);
    Settings s;
    s.dt = h.duration / 4000;
    World w = run_impact(World(p, {m}, {}, PeriodicBox{}, s), 100000);
    const auto rec = w.contact_records();
    ASSERT_EQ(rec.size(), 1u) << m.name;
    EXPECT_NEAR(rec[0].max_overlap / h.overlap, 1, 0.005) << m.name;
    EXPECT_NEAR(rec[0].max_normal_force / h.force, 1, 0.005) << m.name;
    EXPECT_NEAR(rec[0].duration / h.duration, 1, 0.005) << m.name;
    // elastic: the spheres leave with their approach speed
    EXPECT_NEAR(w.synchronized_velocity(0).x(), -v, 1e-3 * v) << m.name;
  }
}

// Unequal materials and sizes (beyond Chung & Ooi's equal pairs): a steel sphere on a glass one.
// The reduced mass, radius and modulus all come from the two bodies here, so a wrong mixing rule
// for unequal materials shows as a wrong peak force and contact time.
TEST(ChungOoi, UnequalSpheresMatchHertzWithTheirReducedModulus) {
  const Material steel = material("steel", 2.1e11, 0.29, 7850), glass = material("glass", 6.3e10, 0.20, 2500);
  Particles p;
  const double r_steel = 0.004, r_glass = 0.01, v = 1.5;
  p.add(Vec3(-r_steel - 1e-5, 0, 0), r_steel, 0, steel.density);
  p.add(Vec3(r_glass + 1e-5, 0, 0), r_glass, 1, glass.density);
  p.velocity[0] = Vec3(v, 0, 0);
  const double m_star = p.mass[0] * p.mass[1] / (p.mass[0] + p.mass[1]), r_star = r_steel * r_glass / (r_steel + r_glass);
  const Hertz h = hertz_impact(m_star, e_star_of(steel, glass), r_star, v);
  // and not the modulus of either pair of equal bodies
  ASSERT_GT(std::abs(h.force / hertz_impact(m_star, e_star_of(steel, steel), r_star, v).force - 1), 0.1);
  Settings s;
  s.dt = h.duration / 4000;
  World w = run_impact(World(p, {steel, glass}, {}, PeriodicBox{}, s), 100000);
  const auto rec = w.contact_records();
  ASSERT_EQ(rec.size(), 1u);
  EXPECT_NEAR(rec[0].max_overlap / h.overlap, 1, 0.005);
  EXPECT_NEAR(rec[0].max_normal_force / h.force, 1, 0.005);
  EXPECT_NEAR(rec[0].duration / h.duration, 1, 0.005);
  // elastic: momentum and kinetic energy as before, so the velocities of a 1-D elastic collision
  const double total = p.mass[0] + p.mass[1];
  EXPECT_NEAR(w.synchronized_velocity(0).x(), (p.mass[0] - p.mass[1]) / total * v, 1e-3 * v);
  EXPECT_NEAR(w.synchronized_velocity(1).x(), 2 * p.mass[0] / total * v, 1e-3 * v);
}

// The pair rules for unequal materials, from the two materials' own moduli: Hertz's E* (above),
// Mindlin's G* with 1/G* = (2 - ν1)/G1 + (2 - ν2)/G2 (Mindlin 1949; Johnson 1985, Eq. 7.35 for the
// tangential compliance), the smaller friction coefficient and the mean damping ratio.
TEST(PairMixing, UnequalMaterialsFollowHertzAndMindlin) {
  const Material a = material("steel", 2.1e11, 0.29, 7850, 0.3, 0.1), b = material("rubber-like", 1.0e7, 0.45, 1100, 0.8, 0.3);
  const PairParameters ab = mix(a, b), ba = mix(b, a);
  EXPECT_NEAR(ab.e_star, e_star_of(a, b), 1e-12 * ab.e_star);
  EXPECT_NEAR(ab.g_star, 1.0 / ((2 - 0.29) / a.shear_modulus + (2 - 0.45) / b.shear_modulus), 1e-12 * ab.g_star);
  EXPECT_DOUBLE_EQ(ab.friction, 0.3);
  EXPECT_DOUBLE_EQ(ab.damping, 0.2);
  // symmetric, and a soft body sets the pair's stiffness
  EXPECT_DOUBLE_EQ(ab.e_star, ba.e_star);
  EXPECT_DOUBLE_EQ(ab.g_star, ba.g_star);
  EXPECT_NEAR(ab.e_star, 1.0e7 / (1 - 0.45 * 0.45), 1e-3 * ab.e_star);
}

TEST(ChungOoi, Test2SphereOnRigidPlaneMatchesHertz) {
  for (const Material& m : {material("aluminium alloy", 7.0e10, 0.30, 2699), material("magnesium alloy", 4.0e10, 0.35, 1800)}) {
    Particles p;
    const double r = 0.1, v = 0.2;
    p.add(Vec3(0, 0, r + 1e-5), r, 0, m.density);
    p.velocity[0] = Vec3(0, 0, -v);
    const std::vector<Material> mats{m, rigid_wall(m)};
    const Hertz h = hertz_impact(p.mass[0], e_star_of(m, mats[1]), r, v);
    Settings s;
    s.dt = h.duration / 4000;
    World w = run_impact(World(p, mats, {Plane{1, Vec3::Zero(), Vec3(0, 0, 1)}}, PeriodicBox{}, s), 100000);
    const auto rec = w.contact_records();
    ASSERT_EQ(rec.size(), 1u);
    EXPECT_EQ(rec[0].j, -1);  // plane 0
    EXPECT_NEAR(rec[0].max_overlap / h.overlap, 1, 0.005) << m.name;
    EXPECT_NEAR(rec[0].max_normal_force / h.force, 1, 0.005) << m.name;
    EXPECT_NEAR(rec[0].duration / h.duration, 1, 0.005) << m.name;
  }
}

TEST(ChungOoi, Test3RestitutionSweepReturnsTheInput) {
  for (const Material& base : {material("alumina", 3.8e11, 0.23, 4000), material("cast iron", 1.0e11, 0.25, 7000)})
    for (const double e : {0.2, 0.4, 0.6, 0.8, 1.0}) {
      Material m = base;
      m.damping = damping_from_restitution(e);
      Material wall = rigid_wall(m);
      Particles p;
      const double r = 0.0025, v = 3.9;
      p.add(Vec3(0, 0, r + 1e-6), r, 0, m.density);
      p.velocity[0] = Vec3(0, 0, -v);
      const Hertz h = hertz_impact(p.mass[0], e_star_of(m, wall), r, v);
      Settings s;
      s.dt = h.duration / 2000;
      World w = run_impact(World(p, {m, wall}, {Plane{1, Vec3::Zero(), Vec3(0, 0, 1)}}, PeriodicBox{}, s), 100000);
      EXPECT_NEAR(w.synchronized_velocity(0).z() / v, e, 0.01 * e) << base.name << " e = " << e;
    }
}

TEST(ChungOoi, RestitutionClosedFormAgreesWithTheIntegratedImpact) {
  for (const double e : {0.1, 0.3, 0.5, 0.7, 0.9, 0.98}) EXPECT_NEAR(restitution_from_damping(damping_from_restitution(e)), e, 2e-4) << e;
  EXPECT_NEAR(restitution_from_damping(0), 1, 1e-6);
}

TEST(ChungOoi, Test4ObliqueImpactsInGrossSlidingMatchTheImpulseSolution) {
  // alumina sphere at 3.9 m/s, μ = 0.092, e = 0.98, no initial spin. Gross sliding throughout the
  // impact when tan θ ≥ (1 + 1/K) μ(1+e), K = I/(mR²) = 2/5; then e_t = 1 - μ(1+e) cot θ and
  // ω' = (5/2) μ(1+e) v_n / R (Maw, Barber & Fawcett 1976; Chung & Ooi 2011, Sect. 3.4)
  const double mu = 0.092, e = 0.98, speed = 3.9, r = 0.0025;
  for (const TangentialModel law : {TangentialModel::thornton_randall, TangentialModel::mindlin})
    for (const double degrees : {40.0, 50.0, 60.0, 70.0, 80.0}) {
      const double theta = degrees * std::numbers::pi / 180;
      ASSERT_GT(std::tan(theta), 3.5 * mu * (1 + e));
      Material m = material("alumina", 3.8e11, 0.23, 4000, mu, damping_from_restitution(e));
      Material wall = rigid_wall(m);
      Particles p;
      p.add(Vec3(0, 0, r + 1e-6), r, 0, m.density);
      const double vn = speed * std::cos(theta), vt = speed * std::sin(theta);
      p.velocity[0] = Vec3(vt, 0, -vn);
      const Hertz h = hertz_impact(p.mass[0], e_star_of(m, wall), r, vn);
      Settings s;
      s.dt = h.duration / 2000;
      s.tangential = law;
      World w = run_impact(World(p, {m, wall}, {Plane{1, Vec3::Zero(), Vec3(0, 0, 1)}}, PeriodicBox{}, s), 100000);
      const Vec3 v_out = w.synchronized_velocity(0), w_out = w.synchronized_angular_velocity(0);
      const double et_exact = 1 - mu * (1 + e) / std::tan(theta), spin_exact = 2.5 * mu * (1 + e) * vn / r;
      EXPECT_NEAR(v_out.x() / vt, et_exact, 0.005) << degrees << "°";
      EXPECT_NEAR(w_out.y() / spin_exact, 1, 0.01) << degrees << "°";  // +y spin: the sphere rolls forward in +x
      EXPECT_NEAR(v_out.z() / vn, e, 0.01) << degrees << "°";
      // rebound angle of the contact point, tan θ_r = v_c' / v_n' with v_c' = v_t' - ω' R:
      // tan θ_r = (tan θ - (7/2) μ(1+e)) / e in gross sliding (Chung & Ooi 2011, Fig. 11)
      const double tan_r = (v_out.x() - w_out.y() * r) / v_out.z();
      const double tan_r_exact = (std::tan(theta) - 3.5 * mu * (1 + e)) / e;
      EXPECT_NEAR(std::atan(tan_r) * 180 / std::numbers::pi, std::atan(tan_r_exact) * 180 / std::numbers::pi, 0.5) << degrees << "°";
    }
}
