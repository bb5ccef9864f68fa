// The contact laws' arithmetic, counted, and this machine's arithmetic peak, measured: the
// compute floor of the force loop (issue: "the compute limit, stated").
//
// Counted: the laws of contact_law.hpp are templates on their number type (lanes.hpp); here they
// are instantiated for a double that counts every operation it takes part in (+ and −, ×, ÷, √,
// ∛, comparisons and min / max). A contact is taken through loading, unloading, reloading and
// sliding with the double laws (the force loop's own arithmetic) and at each of those states one
// step of the law is counted. `select(m, a, b)` evaluates both a and b, in the one-contact code
// too, so the counts are what the one-pair loop executes on that branch; the vector kernel
// executes, for a block, the union of the branches its lanes take.
//
// Peak: W-wide multiplies and adds in 16 independent chains (no fused multiply-add: the kernel is
// compiled without contraction, -ffp-contract=off), divisions and square roots likewise, timed
// at the widest level this CPU runs; the medians of 5 runs, in operations per second per thread.
//
// usage: bench_flops            prints one JSON object (the counts per case and the peaks)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <type_traits>
#include <vector>

#include "dem/contact_law.hpp"
#include "dem/lanes.hpp"
#include "dem/material.hpp"

namespace shearperm::dem::counting {

struct Ops {
  long add = 0, mul = 0, div = 0, sqrt = 0, cbrt = 0, compare = 0;
  long flops() const { return add + mul + div + sqrt + cbrt; }
};
inline Ops ops;

/// A double that counts the operations it takes part in.
struct Counted {
  double v = 0;
  Counted() = default;
  Counted(double x) : v(x) {}  // implicit, as a double literal converts
};

#define SHEARPERM_COUNTED_BINARY(op, field)                                                    \
  inline Counted operator op(Counted a, Counted b) { return ++ops.field, Counted(a.v op b.v); } \
  inline Counted operator op(double a, Counted b) { return ++ops.field, Counted(a op b.v); }    \
  inline Counted operator op(Counted a, double b) { return ++ops.field, Counted(a.v op b); }    \
  inline Counted& operator op##=(Counted& a, Counted b) { return a = a op b; }
SHEARPERM_COUNTED_BINARY(+, add)
SHEARPERM_COUNTED_BINARY(-, add)
SHEARPERM_COUNTED_BINARY(*, mul)
SHEARPERM_COUNTED_BINARY(/, div)
#undef SHEARPERM_COUNTED_BINARY
inline Counted operator-(Counted a) { return Counted(-a.v); }  // a sign flip

#define SHEARPERM_COUNTED_COMPARE(op)                                                   \
  inline bool operator op(Counted a, Counted b) { return ++ops.compare, a.v op b.v; } \
  inline bool operator op(Counted a, double b) { return ++ops.compare, a.v op b; }
SHEARPERM_COUNTED_COMPARE(<)
SHEARPERM_COUNTED_COMPARE(<=)
SHEARPERM_COUNTED_COMPARE(>)
SHEARPERM_COUNTED_COMPARE(>=)
SHEARPERM_COUNTED_COMPARE(==)
#undef SHEARPERM_COUNTED_COMPARE

inline Counted select(bool m, Counted a, Counted b) { return m ? a : b; }
inline Counted max_of(Counted a, Counted b) { return a < b ? b : a; }
inline Counted min_of(Counted a, Counted b) { return b < a ? b : a; }
inline Counted sqrt_of(Counted x) { return ++ops.sqrt, Counted(std::sqrt(x.v)); }
inline Counted cube_root(Counted x) { return ++ops.cbrt, Counted(std::cbrt(x.v)); }

}  // namespace shearperm::dem::counting

namespace {

using namespace shearperm::dem;
using counting::Counted;
using CVec = Vec3Of<Counted>;

CVec counted(const Vec3& v) { return {v[0], v[1], v[2]}; }

struct Case {
  std::string name;
  counting::Ops ops;
};

/// Two quartz grains of 0.5 mm radius (the paper's D50), overlapping by 1e-3 of the radius, with
/// μ and the restitution 0.5.
struct Pair {
  PairParameters mixed;
  double radius = 0.5e-3, mass = 0, overlap = 0.5e-6;
  explicit Pair(double friction) {
    const Material quartz{"quartz", 29e9, 0.15, 2650, friction, 0.5};
    mixed = mix(quartz, quartz);
    mass = 4.0 / 3.0 * M_PI * radius * radius * radius * quartz.density;
  }
};

/// One step of the law at R, the grains' centres on x, the contact point sliding along y at
/// `slip` m/s (and approaching at 1e-3 m/s).
template <class R>
ContactForceOf<R> step(const Pair& pr, double slip, TangentialModel model, ContactStateOf<R>& st, ThorntonRandallStateOf<R>* tr,
                       double dt) {
  using V = Vec3Of<R>;
  const V xi = V::Zero(), xj{R(2 * pr.radius - pr.overlap), R(0.0), R(0.0)};
  const ContactGeometryOf<R> g = sphere_sphere<R>(xi, R(pr.radius), xj, R(pr.radius));
  const V vi{R(1e-3), R(slip), R(0.0)}, zero = V::Zero();
  const ContactInputsOf<R> in{g,
                              relative_velocity(vi, zero, g.arm_i, zero, zero, g.arm_j),
                              R(2.0) * reduced(R(pr.radius), R(pr.radius)),
                              reduced(R(pr.mass), R(pr.mass)),
                              {R(pr.mixed.e_star), R(pr.mixed.g_star), R(pr.mixed.friction), R(pr.mixed.damping)},
                              dt,
                              model,
                              DampingOptions{}};
  if constexpr (std::is_same_v<R, Counted>) counting::ops = {};  // the law's own operations only
  return contact_force<R>(in, st, tr);
}

ContactStateOf<Counted> counted(const ContactState& s) {
  ContactStateOf<Counted> c;
  c.tangential_force = counted(s.tangential_force), c.tangential_energy = s.tangential_energy, c.normal_force = s.normal_force;
  c.touching = s.touching, c.sliding = s.sliding;
  return c;
}

ThorntonRandallStateOf<Counted> counted(const ThorntonRandallState& s) {
  return {s.branch, counted(s.axis), s.turning_load, s.turning_unload, s.previous_normal};
}

/// The operations of one step from the state (st, tr), the contact sliding at `slip`.
Case count(const std::string& name, const Pair& pr, double slip, TangentialModel model, const ContactState& st, const ThorntonRandallState* tr,
           double dt) {
  ContactStateOf<Counted> cs = counted(st);
  ThorntonRandallStateOf<Counted> ct;
  if (tr) ct = counted(*tr);
  step<Counted>(pr, slip, model, cs, tr ? &ct : nullptr, dt);
  if (std::getenv("BENCH_FLOPS_DEBUG"))
    std::fprintf(stderr, "%s: sliding %d -> %d, branch %d -> %d, |F_t| %.3e\n", name.c_str(), st.sliding, cs.sliding, tr ? static_cast<int>(tr->branch) : -1,
                 tr ? static_cast<int>(ct.branch) : -1, st.tangential_force.norm());
  return {name, counting::ops};
}

/// The geometry, relative velocity and reduced radius and mass of a pair, as the force loop
/// computes them before the law, counted.
Case count_geometry() {
  using V = CVec;
  counting::ops = {};
  const V xi = V::Zero(), xj{Counted(0.9995e-3), Counted(0.0), Counted(0.0)};
  const ContactGeometryOf<Counted> g = sphere_sphere<Counted>(xi, Counted(0.5e-3), xj, Counted(0.5e-3));
  const V zero = V::Zero(), vi{Counted(1e-3), Counted(1e-3), Counted(0.0)};
  (void)relative_velocity(vi, zero, g.arm_i, zero, zero, g.arm_j);
  (void)(Counted(2.0) * reduced(Counted(0.5e-3), Counted(0.5e-3))), (void)reduced(Counted(5e-7), Counted(5e-7));
  return {"geometry, relative velocity, reduced radius and mass (every law)", counting::ops};
}

/// The cases: a contact loaded tangentially, reversed, reversed again, then pushed into sliding,
/// with the double law; at the state before each counted step the branch is the one named
/// (BENCH_FLOPS_DEBUG=1 prints each case's sliding flag and branch before and after its step).
std::vector<Case> law_cases() {
  const double dt = 1e-8, slip = 0.05;  // 0.5 µm a step: a few hundred steps from sticking to sliding
  std::vector<Case> out;
  out.push_back(count_geometry());
  {
    const Pair smooth(0.0);
    ContactState st;
    step<double>(smooth, slip, TangentialModel::mindlin, st, nullptr, dt);
    out.push_back(count("Hertz, frictionless (the compaction's contacts)", smooth, slip, TangentialModel::mindlin, st, nullptr, dt));
  }
  const Pair rough(0.5);
  {  // Mindlin: sticking after a few steps, sliding after many
    ContactState st;
    for (int k = 0; k < 5; ++k) step<double>(rough, slip, TangentialModel::mindlin, st, nullptr, dt);
    out.push_back(count("Hertz-Mindlin, sticking", rough, slip, TangentialModel::mindlin, st, nullptr, dt));
    for (int k = 0; k < 5000 && !st.sliding; ++k) step<double>(rough, slip, TangentialModel::mindlin, st, nullptr, dt);
    out.push_back(count(st.sliding ? "Hertz-Mindlin, sliding" : "Hertz-Mindlin, (did not slide)", rough, slip, TangentialModel::mindlin, st, nullptr, dt));
  }
  {  // Thornton-Randall: first loading, virgin, unloading, reloading, sliding
    ContactState st;
    ThorntonRandallState tr;
    // the normal force first, without slip (its first step is a jump of N from 0, which the law takes as full slip)
    for (int k = 0; k < 2; ++k) step<double>(rough, 0.0, TangentialModel::thornton_randall, st, &tr, dt);
    out.push_back(count("Hertz-Thornton-Randall, first loading (takes its axis)", rough, slip, TangentialModel::thornton_randall, st, &tr, dt));
    for (int k = 0; k < 20; ++k) step<double>(rough, slip, TangentialModel::thornton_randall, st, &tr, dt);
    out.push_back(count("Hertz-Thornton-Randall, virgin loading", rough, slip, TangentialModel::thornton_randall, st, &tr, dt));
    for (int k = 0; k < 10; ++k) step<double>(rough, -slip, TangentialModel::thornton_randall, st, &tr, dt);
    const bool unloading = tr.branch == TangentialBranch::unloading;
    out.push_back(count(unloading ? "Hertz-Thornton-Randall, unloading" : "(not unloading)", rough, -slip, TangentialModel::thornton_randall, st, &tr, dt));
    for (int k = 0; k < 3; ++k) step<double>(rough, slip, TangentialModel::thornton_randall, st, &tr, dt);
    const bool reloading = tr.branch == TangentialBranch::reloading;
    out.push_back(count(reloading ? "Hertz-Thornton-Randall, reloading" : "(not reloading)", rough, slip, TangentialModel::thornton_randall, st, &tr, dt));
    for (int k = 0; k < 20000 && !st.sliding; ++k) step<double>(rough, slip, TangentialModel::thornton_randall, st, &tr, dt);
    out.push_back(count(st.sliding ? "Hertz-Thornton-Randall, sliding" : "(did not slide)", rough, slip, TangentialModel::thornton_randall, st, &tr, dt));
  }
  return out;
}

// ---- the machine's peak -------------------------------------------------------------------------

using Clock = std::chrono::steady_clock;

template <class F>
double median_rate(F&& run, double operations) {
  std::vector<double> rate;
  for (int k = 0; k < 5; ++k) {
    const auto t0 = Clock::now();
    const double sink = run();
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (sink == 12345.678) std::printf("#");  // keeps the result alive
    rate.push_back(operations / s);
  }
  std::sort(rate.begin(), rate.end());
  return rate[2];
}

constexpr int kChains = 16;
constexpr long kRepeats = 2'000'000;

/// Multiplies and adds (one of each per chain and repeat) on W lanes.
template <int W>
[[gnu::always_inline]] inline double mul_add_chains() {
  Lanes<W> a[kChains];
  for (int c = 0; c < kChains; ++c) a[c] = Lanes<W>(1.0 + 1e-3 * c);
  const Lanes<W> m(0.999999999), s(1e-9);
  for (long r = 0; r < kRepeats; ++r)
    for (int c = 0; c < kChains; ++c) a[c] = a[c] * m + s;
  double sum = 0;
  for (int c = 0; c < kChains; ++c) sum += a[c][0];
  return sum;
}

/// Divisions (or square roots) on W lanes, one per chain and repeat.
template <int W, bool kSqrt>
[[gnu::always_inline]] inline double slow_chains() {
  Lanes<W> a[kChains];
  for (int c = 0; c < kChains; ++c) a[c] = Lanes<W>(1.0 + 1e-3 * c);
  const Lanes<W> d(1.0000000001);
  for (long r = 0; r < kRepeats / 8; ++r)
    for (int c = 0; c < kChains; ++c) a[c] = kSqrt ? sqrt_of(a[c]) + Lanes<W>(0.5) : a[c] / d;
  double sum = 0;
  for (int c = 0; c < kChains; ++c) sum += a[c][0];
  return sum;
}

struct Peak {
  std::string level;
  int lanes = 1;
  double flops = 0, divisions = 0, square_roots = 0;  // per second, one thread
};

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
__attribute__((target("arch=x86-64-v4"), flatten)) double mul_add_avx512() { return mul_add_chains<8>(); }
__attribute__((target("arch=x86-64-v4"), flatten)) double div_avx512() { return slow_chains<8, false>(); }
__attribute__((target("arch=x86-64-v4"), flatten)) double sqrt_avx512() { return slow_chains<8, true>(); }
__attribute__((target("arch=x86-64-v3"), flatten)) double mul_add_avx2() { return mul_add_chains<4>(); }
__attribute__((target("arch=x86-64-v3"), flatten)) double div_avx2() { return slow_chains<4, false>(); }
__attribute__((target("arch=x86-64-v3"), flatten)) double sqrt_avx2() { return slow_chains<4, true>(); }
#endif

Peak measure_peak() {
  Peak p;
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
  if (__builtin_cpu_supports("x86-64-v4")) {
    p = {"avx512", 8, median_rate(mul_add_avx512, 2.0 * 8 * kChains * kRepeats), median_rate(div_avx512, 8.0 * kChains * (kRepeats / 8)),
         median_rate(sqrt_avx512, 8.0 * kChains * (kRepeats / 8))};
    return p;
  }
  if (__builtin_cpu_supports("x86-64-v3")) {
    p = {"avx2", 4, median_rate(mul_add_avx2, 2.0 * 4 * kChains * kRepeats), median_rate(div_avx2, 4.0 * kChains * (kRepeats / 8)),
         median_rate(sqrt_avx2, 4.0 * kChains * (kRepeats / 8))};
    return p;
  }
#endif
  p = {"sse2", 2, median_rate(mul_add_chains<2>, 2.0 * 2 * kChains * kRepeats), median_rate(slow_chains<2, false>, 2.0 * kChains * (kRepeats / 8)),
       median_rate(slow_chains<2, true>, 2.0 * kChains * (kRepeats / 8))};
  return p;
}

}  // namespace

int main() {
  const std::vector<Case> cases = law_cases();
  const Peak peak = measure_peak();
  std::printf("{\"cases\": [");
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const counting::Ops& o = cases[k].ops;
    std::printf("%s\n {\"case\": \"%s\", \"add\": %ld, \"mul\": %ld, \"div\": %ld, \"sqrt\": %ld, \"cbrt\": %ld, \"compare\": %ld, \"flops\": %ld}",
                k ? "," : "", cases[k].name.c_str(), o.add, o.mul, o.div, o.sqrt, o.cbrt, o.compare, o.flops());
  }
  std::printf("],\n \"peak\": {\"level\": \"%s\", \"lanes\": %d, \"mul_add_flops_per_s\": %.4e, \"divisions_per_s\": %.4e, \"square_roots_per_s\": %.4e}}\n",
              peak.level.c_str(), peak.lanes, peak.flops, peak.divisions, peak.square_roots);
  return 0;
}
