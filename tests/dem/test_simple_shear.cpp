// The simple shear driver (dem/simple_shear): a small frictionless-compacted assembly gets platens,
// settles under the servo and is sheared. Checks: the servo holds σ_yy on the platen within 3%
// (0.5% on average) after the first 1% strain; the strain is the integral of the prescribed speed; the platens move
// rigidly (bottom still, every top grain by the platen's displacement); the energy balance closes;
// a saved state continues bit for bit; bad settings are refused. The impedance servo's wave speed
// is that of a spring chain on a simple cubic lattice, and it settles in physical time.
#include <cmath>
#include <iostream>
#include <sstream>

#include <gtest/gtest.h>

#include "dem/packing.hpp"
#include "dem/simple_shear.hpp"

using namespace shearperm;
using namespace shearperm::dem;

namespace {

const Material kQuartz{"quartz", 29e9, 0.15, 2650, 0.5, 0.12};

struct Compacted {
  Particles grains;
  PeriodicBox cell;
};

/// ~600 grains of the paper's sand compacted frictionless to 416 kPa in a 6 x 12 x 5 mm cell.
const Compacted& compacted() {
  static const Compacted c = [] {
    PeriodicBox sparse;
    sparse.hi = Vec3(6e-3, 12e-3, 5e-3) * std::cbrt(0.65 / 0.25);
    sparse.periodic = {true, true, true};
    const Particles p = sparse_random_packing(LogNormalPsd::from_d10(1e-3, 0.754e-3), sparse, 0.25, 0, 2650, 7);
    Material frictionless = kQuartz;
    frictionless.friction = 0;
    Settings s;
    s.safety = 0.3;
    World w(p, {frictionless}, {}, sparse, s);
    CompactionSettings cs;
    if (!compact_isotropic(w, cs).reached) throw std::runtime_error("compaction failed");
    Compacted out;
    for (std::size_t id = 0; id < w.particles().size(); ++id) {
      const std::size_t i = w.index_of(id);
      out.grains.add(w.particles().position[i], w.particles().radius[i], 0, 2650);
    }
    out.cell = w.box();
    return out;
  }();
  return c;
}

ShearSettings shear_settings() {
  ShearSettings s;
  s.platen_thickness = 2e-3;
  s.shear_rate = 2e-3 / (1e-3 * std::sqrt(2650 / 416e3));  // I = 2e-3
  return s;
}

Settings world_settings() {
  Settings s;
  s.safety = 0.3;
  s.record_contacts = false;
  return s;
}

}  // namespace

TEST(SimpleShear, ServoHoldsTheVerticalStressAndThePlatensMoveRigidly) {
  const Compacted& c = compacted();
  SimpleShear sh(c.grains, {kQuartz}, c.cell, world_settings(), shear_settings());
  ASSERT_TRUE(sh.settle(0.02, 300, 50000).held);
  const double h0 = sh.initial_height();
  EXPECT_NEAR(h0, c.cell.length(1) - 4e-3, 0.02 * h0);  // settling moves the platen a little only
  std::vector<Vec3> bottom_start, top_start;
  for (std::size_t id = 0; id < c.grains.size(); ++id) {
    const Vec3& x = sh.world().particles().position[sh.world().index_of(id)];
    if (sh.platen_of(id) == Platen::bottom) bottom_start.push_back(x);
    if (sh.platen_of(id) == Platen::top) top_start.push_back(x);
  }
  double worst = 0, sum = 0;
  long checked = 0;
  while (sh.strain() < 0.04) {
    sh.step();
    if (sh.strain() > 0.01 && sh.shear_steps() % 20 == 0) {
      worst = std::max(worst, std::abs(sh.platen_normal_stress() / 416e3 - 1));
      sum += sh.platen_normal_stress() / 416e3 - 1;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
  // the impedance servo lets a passing wave's stress show on the platen (σ - σ* = Z v: it absorbs
  // the wave instead of reflecting it), and its integral removes the mean error
  EXPECT_LT(worst, 0.03) << "largest servo error after 1% strain";
  EXPECT_LT(std::abs(sum / checked), 0.005) << "mean servo error after 1% strain";
  // u_x = ∫ v dt with the linear ramp: γ̇ H0 (t - t_ramp/2)
  const ShearSettings s = shear_settings();
  const double t = sh.shear_steps() * sh.world().dt(), ramp = s.ramp_strain / s.shear_rate;
  EXPECT_NEAR(sh.strain(), s.shear_rate * (t - 0.5 * ramp), 1e-3 * sh.strain());
  // rigid platens
  std::size_t b = 0, k = 0;
  const Particles& p = sh.world().particles();
  const double lx = sh.world().box().length(0);
  for (std::size_t id = 0; id < c.grains.size(); ++id) {
    const std::size_t i = sh.world().index_of(id);
    if (sh.platen_of(id) == Platen::bottom) {
      EXPECT_EQ(p.position[i], bottom_start[b++]);
    } else if (sh.platen_of(id) == Platen::top) {  // every top grain moved by the platen's (u_x, u_y, 0)
      const Vec3 d = p.position[i] - top_start[k++];
      EXPECT_NEAR(d.x() - lx * std::nearbyint((d.x() - sh.strain() * h0) / lx), sh.strain() * h0, 1e-12);
      EXPECT_NEAR(d.y(), sh.height() - h0, 1e-12);
      EXPECT_EQ(d.z(), 0.0);
      EXPECT_EQ(p.rotation[i].norm(), 0.0);
    }
  }
  // the mobilized friction is that of a dense granular sample (tan 20°-40°)
  EXPECT_GT(sh.platen_shear_stress() / sh.platen_normal_stress(), std::tan(20 * M_PI / 180));
  EXPECT_LT(sh.platen_shear_stress() / sh.platen_normal_stress(), std::tan(40 * M_PI / 180));
  const Energy e = sh.world().energy();
  EXPECT_GT(e.external_work, 0);
  EXPECT_LT(std::abs(e.balance()), 0.02 * e.external_work) << e.balance() << " of " << e.external_work;
  EXPECT_GT(e.friction, 0.3 * e.external_work);  // shearing dissipates by sliding
}

TEST(SimpleShear, SavedStateContinuesBitForBit) {
  const Compacted& c = compacted();
  SimpleShear a(c.grains, {kQuartz}, c.cell, world_settings(), shear_settings());
  a.settle(0.02, 100, 20000);
  for (int k = 0; k < 300; ++k) a.step();
  std::stringstream saved;
  a.save(saved);
  SimpleShear b(c.grains, {kQuartz}, c.cell, world_settings(), shear_settings());
  b.load(saved);
  for (int k = 0; k < 300; ++k) a.step(), b.step();
  EXPECT_EQ(a.strain(), b.strain());
  EXPECT_EQ(a.height(), b.height());
  EXPECT_EQ(a.platen_normal_stress(), b.platen_normal_stress());
  EXPECT_EQ(a.world().energy().friction, b.world().energy().friction);
}

TEST(SimpleShear, RefusesImpossibleSettings) {
  const Compacted& c = compacted();
  ShearSettings s = shear_settings();
  s.platen_thickness = 0.3 * c.cell.length(1);
  EXPECT_THROW(SimpleShear(c.grains, {kQuartz}, c.cell, world_settings(), s), std::invalid_argument);
  s = shear_settings();
  s.vertical_stress = 0;
  EXPECT_THROW(SimpleShear(c.grains, {kQuartz}, c.cell, world_settings(), s), std::invalid_argument);
  s = shear_settings();
  s.servo_gain = 1.5;
  EXPECT_THROW(SimpleShear(c.grains, {kQuartz}, c.cell, world_settings(), s), std::invalid_argument);
  s = shear_settings();
  s.impedance_factor = 1e-3;  // a dashpot so soft that the platen would overshoot every step
  EXPECT_THROW(SimpleShear(c.grains, {kQuartz}, c.cell, world_settings(), s), std::invalid_argument);
  s.servo = ServoLaw::step_fraction;  // the impedance factor is the impedance law's alone
  EXPECT_NO_THROW(SimpleShear(c.grains, {kQuartz}, c.cell, world_settings(), s));
  PeriodicBox open = c.cell;
  open.periodic[1] = false;
  EXPECT_THROW(SimpleShear(c.grains, {kQuartz}, open, world_settings(), shear_settings()), std::invalid_argument);
}

// Equal spheres on a simple cubic lattice, spacing l = 2r - δ (every grain pressed on its six
// neighbours): under a strain along y only the y-contacts stretch, so the lattice is a set of
// spring chains, mass m and Hertz tangent stiffness k = 2 E* √(R* δ) (E* = E / (2 (1 - ν²)),
// R* = r / 2), and its long-wave P speed is c = l √(k / m). The servo's Voigt estimate counts the
// chain springs between free grains only: n_free - 1 of them over the free height n_free l, so
// c² = (n_free - 1) / n_free × k l² / m exactly.
TEST(SimpleShear, WaveSpeedIsTheSpringChainsOnASimpleCubicLattice) {
  const double r = 0.5e-3, overlap = 2e-6, l = 2 * r - overlap;
  const int n = 12;  // layers in each axis; one bottom and one top platen layer
  Particles p;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) p.add(Vec3((i + 0.5) * l, (j + 0.5) * l, (k + 0.5) * l), r, 0, 2650);
  PeriodicBox cell;
  cell.hi = Vec3::Constant(n * l);
  cell.periodic = {true, true, true};
  ShearSettings s = shear_settings();
  s.platen_thickness = l;
  const SimpleShear sh(p, {kQuartz}, cell, world_settings(), s);
  const double young = 2 * kQuartz.shear_modulus * (1 + kQuartz.poisson);
  const double e_star = young / (2 * (1 - kQuartz.poisson * kQuartz.poisson));
  const double k = 2 * e_star * std::sqrt(0.5 * r * overlap), m = 2650 * 4 / 3.0 * M_PI * r * r * r;
  const int free_layers = n - 2;
  const double expected = std::sqrt((free_layers - 1.0) / free_layers * k * l * l / m);
  EXPECT_NEAR(sh.wave_speed(), expected, 1e-9 * expected);
  EXPECT_NEAR(sh.impedance(), m / (l * l * l) * expected, 1e-9 * m / (l * l * l) * expected);
}

// The impedance servo's response is a physical time (Z and the integral time T_i from the packing,
// nothing counted in steps): from the same packing (compacted to 416 kPa) loaded to 520 kPa, it
// takes the same time to bring σ_yy within 0.5% at twice the step (measured: 0.6% apart).
TEST(SimpleShear, ImpedanceServoSettlesInPhysicalTime) {
  const Compacted& c = compacted();
  constexpr long kHold = 50;  // steps σ_yy must stay within the tolerance: a number of steps, taken off below
  const auto time_to_settle = [&](double safety) {
    ShearSettings s = shear_settings();
    s.vertical_stress = 520e3;
    Settings w = world_settings();
    w.safety = safety;
    SimpleShear sh(c.grains, {kQuartz}, c.cell, w, s);
    const SettleResult r = sh.settle(0.005, kHold, 200000);
    EXPECT_TRUE(r.held) << "error " << r.error;
    return r.time * static_cast<double>(r.steps - kHold) / static_cast<double>(r.steps);
  };
  const double fine = time_to_settle(0.3), coarse = time_to_settle(0.6);
  EXPECT_NEAR(coarse / fine, 1.0, 0.05) << fine << " s at safety 0.3, " << coarse << " s at 0.6";
}
