#include "dem/contact_lanes.hpp"

#include <algorithm>
#include <cstdint>

#include "dem/contact_records.hpp"
#include "dem/lanes.hpp"

namespace shearperm::dem {
namespace {

/// Lane `l` of a 3-vector of lanes, and the same set from an Eigen vector.
template <int W>
SHEARPERM_LANE_INLINE Vec3 lane(const LaneVec3<Lanes<W>>& v, int l) { return {v.x[l], v.y[l], v.z[l]}; }
template <int W>
SHEARPERM_LANE_INLINE void set_lane(LaneVec3<Lanes<W>>& v, int l, const Vec3& x) { v.x.set(l, x[0]), v.y.set(l, x[1]), v.z.set(l, x[2]); }
template <int W>
SHEARPERM_LANE_INLINE void set_mask_lane(LaneMask<W>& m, int l, bool on) { m.bits[l] = on ? -1 : 0; }

/// Pass 1: release the listed pairs that do not touch, list the ones that do (in list order).
void gather_touching(const PairBatch& b, TouchingPairs& out) {
  const Particles& p = *b.particles;
  NeighbourList& list = *b.list;
  out.clear();
  for (std::size_t k = b.first; k < b.last; ++k) {
    const auto i = static_cast<std::size_t>(list.pairs[k].i), j = static_cast<std::size_t>(list.pairs[k].j);
    const Vec3 d = b.box->minimum_image_wrapped(p.position[j] - p.position[i]);
    const double reach = p.radius[i] + p.radius[j];
    if (d.squaredNorm() >= reach * reach) {  // most listed pairs are only near
      if (list.state[k].touching) release(list.state[k], list.tr.empty() ? nullptr : &list.tr[k]);
      continue;
    }
    out.pair.push_back(static_cast<std::uint32_t>(k));
    out.dx.push_back(d[0]), out.dy.push_back(d[1]), out.dz.push_back(d[2]);
  }
}

/// Pass 2 for W lanes: the touching pairs [start, start + count) of `t` (count ≤ W; the lanes past
/// count repeat the last pair and are not written back).
template <int W>
SHEARPERM_LANE_INLINE void step_block(const PairBatch& b, const TouchingPairs& t, std::size_t start, int count, PairSums& sums) {
  using R = Lanes<W>;
  using V = LaneVec3<R>;
  const Particles& p = *b.particles;
  NeighbourList& list = *b.list;
  const bool with_tr = !list.tr.empty();
  V xi, d, vi, wi, vj, wj;
  R ri, rj, mi, mj, e_star, g_star, friction, damping;
  ContactStateOf<R> st;
  ThorntonRandallStateOf<R> tr;
  for (int l = 0; l < W; ++l) {  // load lane by lane
    const std::size_t n = start + static_cast<std::size_t>(std::min(l, count - 1));
    const std::size_t k = t.pair[n];
    const auto i = static_cast<std::size_t>(list.pairs[k].i), j = static_cast<std::size_t>(list.pairs[k].j);
    set_lane(xi, l, p.position[i]), set_lane(d, l, Vec3(t.dx[n], t.dy[n], t.dz[n]));
    set_lane(vi, l, p.velocity[i]), set_lane(wi, l, p.angular_velocity[i]);
    set_lane(vj, l, p.velocity[j]), set_lane(wj, l, p.angular_velocity[j]);
    ri.set(l, p.radius[i]), rj.set(l, p.radius[j]), mi.set(l, p.mass[i]), mj.set(l, p.mass[j]);
    const PairParameters& pp = b.mixed[static_cast<std::size_t>(p.material[i]) * b.materials + static_cast<std::size_t>(p.material[j])];
    e_star.set(l, pp.e_star), g_star.set(l, pp.g_star), friction.set(l, pp.friction), damping.set(l, pp.damping);
    const ContactState& s = list.state[k];
    set_lane(st.tangential_force, l, s.tangential_force);
    st.tangential_energy.set(l, s.tangential_energy), st.normal_force.set(l, s.normal_force);
    set_mask_lane(st.sliding, l, s.sliding), set_mask_lane(st.touching, l, true);
    if (with_tr) {
      const ThorntonRandallState& m = list.tr[k];
      tr.branch.set(l, static_cast<double>(m.branch)), set_lane(tr.axis, l, m.axis);
      tr.turning_load.set(l, m.turning_load), tr.turning_unload.set(l, m.turning_unload), tr.previous_normal.set(l, m.previous_normal);
    }
  }
  // the one-pair loop's geometry: j's centre at x_i + d, the branch taken back from the two
  const ContactGeometryOf<R> g = sphere_sphere<R>(xi, ri, xi + d, rj);
  const ContactInputsOf<R> in{g,
                              relative_velocity(vi, wi, g.arm_i, vj, wj, g.arm_j),
                              2.0 * reduced(ri, rj),
                              b.reduced_damping_mass ? reduced(mi, mj) : min_of(mi, mj),
                              {e_star, g_star, friction, damping},
                              b.ds_dt,
                              b.tangential,
                              b.damping};
  const ContactForceOf<R> cf = contact_force<R>(in, st, with_tr ? &tr : nullptr);
  const V torque_i = g.arm_i.cross(cf.on_i), torque_j = g.arm_j.cross(cf.on_i);
  const V virial = affine_term(d, g.normal, cf.hertz_force, st.tangential_force);
  std::vector<Vec3>& fo = *b.force;
  std::vector<Vec3>& to = *b.torque;
  for (int l = 0; l < count; ++l) {  // write back pair by pair, in list order
    const std::size_t k = t.pair[start + static_cast<std::size_t>(l)];
    const auto i = static_cast<std::size_t>(list.pairs[k].i), j = static_cast<std::size_t>(list.pairs[k].j);
    ContactState& s = list.state[k];
    s.tangential_force = lane(st.tangential_force, l);
    s.tangential_energy = st.tangential_energy[l], s.normal_force = st.normal_force[l];
    s.sliding = st.sliding[l], s.touching = true;
    if (with_tr) {
      ThorntonRandallState& m = list.tr[k];
      m.branch = static_cast<TangentialBranch>(static_cast<int>(tr.branch[l]));
      m.axis = lane(tr.axis, l);
      m.turning_load = tr.turning_load[l], m.turning_unload = tr.turning_unload[l], m.previous_normal = tr.previous_normal[l];
    }
    if (b.record_contacts) record_touch(list.history[k], g.overlap[l], s.normal_force, b.time, b.record_dt);
    const Vec3 f = lane(cf.on_i, l);
    fo[i] += f, fo[j] -= f;
    to[i] += lane(torque_i, l), to[j] -= lane(torque_j, l);
    sums.friction += cf.friction_work[l], sums.viscous += cf.viscous_work[l], sums.elastic += cf.elastic_energy[l];
    sums.virial += lane(virial, l);
  }
}

template <int W>
SHEARPERM_LANE_INLINE void pair_contacts(const PairBatch& b, PairSums& sums) {
  TouchingPairs& touching = *b.touching;
  gather_touching(b, touching);
  const std::size_t n = touching.pair.size();
  for (std::size_t start = 0; start < n; start += W)
    step_block<W>(b, touching, start, static_cast<int>(std::min<std::size_t>(W, n - start)), sums);
}

template <int W>
SHEARPERM_LANE_INLINE void cube_roots(const double* x, double* y, std::size_t n) {
  for (std::size_t k = 0; k < n; k += W) {
    Lanes<W> in(0.0);
    for (int l = 0; l < W && k + static_cast<std::size_t>(l) < n; ++l) in.set(l, x[k + static_cast<std::size_t>(l)]);
    const Lanes<W> out = cube_root(in);
    for (int l = 0; l < W && k + static_cast<std::size_t>(l) < n; ++l) y[k + static_cast<std::size_t>(l)] = out[l];
  }
}

// one kernel per level: everything the template calls is inlined into it and compiled for the level
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
#define SHEARPERM_X86_LEVELS 1
__attribute__((target("arch=x86-64-v4"), flatten)) void pair_contacts_avx512(const PairBatch& b, PairSums& s) { pair_contacts<8>(b, s); }
__attribute__((target("arch=x86-64-v3"), flatten)) void pair_contacts_avx2(const PairBatch& b, PairSums& s) { pair_contacts<4>(b, s); }
__attribute__((target("arch=x86-64-v4"), flatten)) void cube_roots_avx512(const double* x, double* y, std::size_t n) { cube_roots<8>(x, y, n); }
__attribute__((target("arch=x86-64-v3"), flatten)) void cube_roots_avx2(const double* x, double* y, std::size_t n) { cube_roots<4>(x, y, n); }
#endif
__attribute__((flatten)) void pair_contacts_sse2(const PairBatch& b, PairSums& s) { pair_contacts<2>(b, s); }
__attribute__((flatten)) void cube_roots_sse2(const double* x, double* y, std::size_t n) { cube_roots<2>(x, y, n); }

}  // namespace

LaneIsa best_lane_isa() {
#ifdef SHEARPERM_X86_LEVELS
  if (__builtin_cpu_supports("x86-64-v4")) return LaneIsa::avx512;
  if (__builtin_cpu_supports("x86-64-v3")) return LaneIsa::avx2;
#endif
  return LaneIsa::sse2;
}

LaneIsa runnable_lane_isa(LaneIsa isa) {
  const LaneIsa best = best_lane_isa();
  if (isa == LaneIsa::automatic) return best;
  return static_cast<int>(isa) <= static_cast<int>(best) ? isa : best;
}

std::string lane_isa_name(LaneIsa isa) {
  switch (isa) {
    case LaneIsa::automatic: return "automatic";
    case LaneIsa::sse2: return "sse2";
    case LaneIsa::avx2: return "avx2";
    case LaneIsa::avx512: return "avx512";
  }
  return "?";
}

int lane_width(LaneIsa isa) {
  switch (runnable_lane_isa(isa)) {
    case LaneIsa::avx512: return 8;
    case LaneIsa::avx2: return 4;
    default: return 2;
  }
}

void cube_root_lanes(LaneIsa isa, const double* x, double* y, std::size_t n) {
  switch (runnable_lane_isa(isa)) {
#ifdef SHEARPERM_X86_LEVELS
    case LaneIsa::avx512: cube_roots_avx512(x, y, n); return;
    case LaneIsa::avx2: cube_roots_avx2(x, y, n); return;
#endif
    default: cube_roots_sse2(x, y, n); return;
  }
}

void add_pair_contacts_lanes(LaneIsa isa, const PairBatch& batch, PairSums& sums) {
  switch (runnable_lane_isa(isa)) {
#ifdef SHEARPERM_X86_LEVELS
    case LaneIsa::avx512: pair_contacts_avx512(batch, sums); return;
    case LaneIsa::avx2: pair_contacts_avx2(batch, sums); return;
#endif
    default: pair_contacts_sse2(batch, sums); return;
  }
}

}  // namespace shearperm::dem
