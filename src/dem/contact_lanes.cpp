#include "dem/contact_lanes.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
#include <immintrin.h>
#endif

#include "dem/contact_records.hpp"
#include "dem/lanes.hpp"

namespace shearperm::dem {
namespace {

/// Staging rows for the lanes: a block's inputs are written pair by pair into rows of W doubles,
/// then each row is loaded as one vector (and the outputs the other way), which costs less than
/// inserting every double into its vector lane by lane.
constexpr int kRowCount = 36;  // Row's inputs (checked below)

template <int W>
struct Rows {
  alignas(64) double row[kRowCount][W];
  SHEARPERM_LANE_INLINE void put(int r, int l, double x) { row[r][l] = x; }
  SHEARPERM_LANE_INLINE void put(int r, int l, const Vec3& x) { row[r][l] = x[0], row[r + 1][l] = x[1], row[r + 2][l] = x[2]; }
  SHEARPERM_LANE_INLINE Lanes<W> lanes(int r) const {
    Lanes<W> out;
    std::memcpy(&out.v, row[r], sizeof out.v);
    return out;
  }
  SHEARPERM_LANE_INLINE LaneVec3<Lanes<W>> vec(int r) const { return {lanes(r), lanes(r + 1), lanes(r + 2)}; }
  SHEARPERM_LANE_INLINE void store(int r, const Lanes<W>& x) { std::memcpy(row[r], &x.v, sizeof x.v); }
  SHEARPERM_LANE_INLINE void store(int r, const LaneVec3<Lanes<W>>& x) { store(r, x.x), store(r + 1, x.y), store(r + 2, x.z); }
  SHEARPERM_LANE_INLINE Vec3 vec3(int r, int l) const { return {row[r][l], row[r + 1][l], row[r + 2][l]}; }
};

/// The widest block (AVX-512's 8 lanes).
constexpr std::size_t kMaxLanes = 8;

/// W consecutive doubles as lanes.
template <int W>
SHEARPERM_LANE_INLINE Lanes<W> load_lanes(const double* x) {
  Lanes<W> out;
  std::memcpy(&out.v, x, sizeof out.v);
  return out;
}

/// The rows of a block's inputs and outputs (a 3-vector takes three).
enum Row : int {
  // inputs
  kXi = 0, kVi = 3, kWi = 6, kVj = 9, kWj = 12, kRi = 15, kRj, kMi, kMj, kEStar, kGStar, kFriction, kDamping,
  kTangential = 23, kTangentialEnergy = 26, kNormalForce, kSliding, kBranch, kAxis = 30, kTurningLoad = 33, kTurningUnload,
  kPreviousNormal,
  kInputRows,
  // outputs (over the inputs, once these are loaded; the contact states go back to their own rows)
  kOnI = 0, kTorqueI = 3, kTorqueJ = 6, kVirial = 9, kOverlap = 12, kFrictionWork, kViscousWork, kElastic, kOutputsEnd
};
static_assert(kOutputsEnd <= kTangential, "the outputs must not overwrite the contact states' rows");
static_assert(kInputRows <= kRowCount, "Rows holds every input row");

/// Pass 1's list sized for the batch: room for a whole block past the last pair (a block loads its
/// branch vectors as W consecutive doubles; the lanes past its count read what lies there and are
/// never written back).
inline void make_room(const PairBatch& b, TouchingPairs& out) {
  const std::size_t room = b.last - b.first + kMaxLanes;
  if (out.pair.size() < room) out.pair.resize(room), out.dx.resize(room), out.dy.resize(room), out.dz.resize(room);
}

/// Pass 1 for listed pair k: its branch vector written at n, kept (n + 1 returned) when the two
/// touch; released when they touched and no longer do.
SHEARPERM_LANE_INLINE std::size_t test_pair(const PairBatch& b, std::size_t k, TouchingPairs& out, std::size_t n) {
  const Particles& p = *b.particles;
  NeighbourList& list = *b.list;
  const auto i = static_cast<std::size_t>(list.pairs[k].i), j = static_cast<std::size_t>(list.pairs[k].j);
  const Vec3 d = b.box->minimum_image_wrapped(p.position[j] - p.position[i]);
  const double reach = p.radius[i] + p.radius[j];
  const bool touching = !(d.squaredNorm() >= reach * reach);
  // written always, kept when touching: no branch on a test that goes either way pair by pair
  out.pair[n] = static_cast<std::uint32_t>(k), out.dx[n] = d[0], out.dy[n] = d[1], out.dz[n] = d[2];
  if (!touching & list.state[k].touching) release(list.state[k], list.tr.empty() ? nullptr : &list.tr[k]);  // rare
  return n + (touching ? 1 : 0);
}

/// Pass 1: release the listed pairs that do not touch, list the ones that do (in list order).
void gather_touching(const PairBatch& b, TouchingPairs& out) {
  make_room(b, out);
  std::size_t n = 0;
  for (std::size_t k = b.first; k < b.last; ++k) n = test_pair(b, k, out, n);
  out.count = n;
}

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
#define SHEARPERM_X86_LEVELS 1
/// x[index[l]] in lane l (the masked form: the unmasked one reads an undefined register that GCC 12 warns about).
__attribute__((target("arch=x86-64-v4"))) inline __m512d gather(__m256i index, const double* x) {
  return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xff, index, x, 8);
}

/// Pass 1 at AVX-512, eight listed pairs at a time: the same branch vectors, touching test and
/// list as gather_touching (the same operations on the same numbers, so the same bits), by gathers
/// and compressing stores. About a third of the kernel's time went to pass 1 pair by pair (the
/// bench packing lists ~2.1 pairs per touching one).
__attribute__((target("arch=x86-64-v4"))) void gather_touching_x8(const PairBatch& b, TouchingPairs& out) {
  const Particles& p = *b.particles;
  NeighbourList& list = *b.list;
  make_room(b, out);
  const double* position = p.position.data()->data();  // Vec3: three packed doubles
  const double* radius = p.radius.data();
  __m512d length[3], half[3];
  for (int a = 0; a < 3; ++a) {
    // a non-periodic axis: a half-length no difference exceeds, so it is never wrapped
    const double l = b.box->periodic[a] ? b.box->hi[a] - b.box->lo[a] : 0.0;
    length[a] = _mm512_set1_pd(l), half[a] = _mm512_set1_pd(b.box->periodic[a] ? 0.5 * l : HUGE_VAL);
  }
  const __m512i lane = _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0);
  // ContactState's `touching` flag, eight states apart (gathered as 32-bit words, its byte kept)
  const __m256i state_offset = _mm256_mullo_epi32(_mm256_set_epi32(7, 6, 5, 4, 3, 2, 1, 0), _mm256_set1_epi32(sizeof(ContactState)));
  static_assert(sizeof(ContactState) * 8 < (1u << 31), "state offsets fit 32 bits");
  const auto touching_at = static_cast<int>(offsetof(ContactState, touching));
  std::size_t n = 0, k = b.first;
  for (; k + 8 <= b.last; k += 8) {
    // eight (i, j) pairs: 16 int32, i in the even and j in the odd places
    const __m512i ij = _mm512_loadu_si512(static_cast<const void*>(&list.pairs[k]));
    const __m256i i = _mm512_maskz_cvtepi64_epi32(0xff, ij);
    const __m256i j = _mm512_maskz_cvtepi64_epi32(0xff, _mm512_maskz_srli_epi64(0xff, ij, 32));
    const __m256i i3 = _mm256_mullo_epi32(i, _mm256_set1_epi32(3)), j3 = _mm256_mullo_epi32(j, _mm256_set1_epi32(3));
    __m512d d[3];
    for (int a = 0; a < 3; ++a) {
      const __m512d xj = gather(j3, position + a), xi = gather(i3, position + a);
      const __m512d raw = _mm512_sub_pd(xj, xi);
      // PeriodicBox::minimum_image_wrapped: raw − l above l/2, raw + l below −l/2
      const __mmask8 above = _mm512_cmp_pd_mask(raw, half[a], _CMP_GT_OQ);
      const __mmask8 below = _mm512_cmp_pd_mask(raw, _mm512_sub_pd(_mm512_setzero_pd(), half[a]), _CMP_LT_OQ);
      d[a] = _mm512_mask_add_pd(_mm512_mask_sub_pd(raw, above, raw, length[a]), below & ~above, raw, length[a]);
    }
    const __m512d reach = _mm512_add_pd(gather(i, radius), gather(j, radius));
    const __m512d squared = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(d[0], d[0]), _mm512_mul_pd(d[1], d[1])), _mm512_mul_pd(d[2], d[2]));
    const __mmask8 touching = _mm512_cmp_pd_mask(squared, _mm512_mul_pd(reach, reach), _CMP_NGE_UQ);  // !(d² ≥ reach²)
    // kept entries packed to the front, stored whole at n (the room past the count takes the rest)
    const __m256i index = _mm512_maskz_cvtepi64_epi32(0xff, _mm512_add_epi64(lane, _mm512_set1_epi64(static_cast<long long>(k))));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(&out.pair[n]), _mm256_maskz_compress_epi32(touching, index));
    _mm512_storeu_pd(&out.dx[n], _mm512_maskz_compress_pd(touching, d[0]));
    _mm512_storeu_pd(&out.dy[n], _mm512_maskz_compress_pd(touching, d[1]));
    _mm512_storeu_pd(&out.dz[n], _mm512_maskz_compress_pd(touching, d[2]));
    n += static_cast<std::size_t>(__builtin_popcount(touching));
    // pairs that touched and no longer do (rare): released
    const __m256i flags = _mm256_mmask_i32gather_epi32(_mm256_setzero_si256(), 0xff, state_offset,
                                                       reinterpret_cast<const char*>(&list.state[k]) + touching_at, 1);
    const __mmask8 touched = _mm256_test_epi32_mask(flags, _mm256_set1_epi32(0xff));
    for (unsigned released = touched & ~touching & 0xffu; released != 0; released &= released - 1) {
      const std::size_t r = k + static_cast<std::size_t>(__builtin_ctz(released));
      release(list.state[r], list.tr.empty() ? nullptr : &list.tr[r]);
    }
  }
  for (; k < b.last; ++k) n = test_pair(b, k, out, n);  // the last few, pair by pair
  out.count = n;
}
#endif

/// A block's inputs into its rows, pair by pair: the touching pairs [start, start + count) of `t`
/// (count ≤ W; the lanes past count repeat the last pair).
template <int W>
SHEARPERM_LANE_INLINE void stage_inputs(const PairBatch& b, const TouchingPairs& t, std::size_t start, int count, Rows<W>& rows) {
  const Particles& p = *b.particles;
  const NeighbourList& list = *b.list;
  const bool with_tr = !list.tr.empty();
  for (int l = 0; l < W; ++l) {
    const std::size_t n = start + static_cast<std::size_t>(std::min(l, count - 1));
    const std::size_t k = t.pair[n];
    const auto i = static_cast<std::size_t>(list.pairs[k].i), j = static_cast<std::size_t>(list.pairs[k].j);
    rows.put(kXi, l, p.position[i]);
    rows.put(kVi, l, p.velocity[i]), rows.put(kWi, l, p.angular_velocity[i]);
    rows.put(kVj, l, p.velocity[j]), rows.put(kWj, l, p.angular_velocity[j]);
    rows.put(kRi, l, p.radius[i]), rows.put(kRj, l, p.radius[j]), rows.put(kMi, l, p.mass[i]), rows.put(kMj, l, p.mass[j]);
    const PairParameters& pp = b.mixed[static_cast<std::size_t>(p.material[i]) * b.materials + static_cast<std::size_t>(p.material[j])];
    rows.put(kEStar, l, pp.e_star), rows.put(kGStar, l, pp.g_star), rows.put(kFriction, l, pp.friction), rows.put(kDamping, l, pp.damping);
    const ContactState& s = list.state[k];
    rows.put(kTangential, l, s.tangential_force), rows.put(kTangentialEnergy, l, s.tangential_energy);
    rows.put(kNormalForce, l, s.normal_force), rows.put(kSliding, l, s.sliding ? 1.0 : 0.0);
    if (with_tr) {
      const ThorntonRandallState& m = list.tr[k];
      rows.put(kBranch, l, static_cast<double>(m.branch)), rows.put(kAxis, l, m.axis);
      rows.put(kTurningLoad, l, m.turning_load), rows.put(kTurningUnload, l, m.turning_unload), rows.put(kPreviousNormal, l, m.previous_normal);
    }
  }
}

/// A block's outputs from its rows, pair by pair in list order: states, records, forces and
/// torques, the sums.
template <int W>
SHEARPERM_LANE_INLINE void write_back(const PairBatch& b, const TouchingPairs& t, std::size_t start, int count, const Rows<W>& rows,
                                      PairSums& sums) {
  NeighbourList& list = *b.list;
  const bool with_tr = !list.tr.empty();
  std::vector<Vec3>& fo = *b.force;
  std::vector<Vec3>& to = *b.torque;
  for (int l = 0; l < count; ++l) {
    const std::size_t k = t.pair[start + static_cast<std::size_t>(l)];
    const auto i = static_cast<std::size_t>(list.pairs[k].i), j = static_cast<std::size_t>(list.pairs[k].j);
    ContactState& s = list.state[k];
    s.tangential_force = rows.vec3(kTangential, l);
    s.tangential_energy = rows.row[kTangentialEnergy][l], s.normal_force = rows.row[kNormalForce][l];
    s.sliding = rows.row[kSliding][l] != 0.0, s.touching = true;
    if (with_tr) {
      ThorntonRandallState& m = list.tr[k];
      m.branch = static_cast<TangentialBranch>(static_cast<int>(rows.row[kBranch][l]));
      m.axis = rows.vec3(kAxis, l);
      m.turning_load = rows.row[kTurningLoad][l], m.turning_unload = rows.row[kTurningUnload][l];
      m.previous_normal = rows.row[kPreviousNormal][l];
    }
    if (b.record_contacts) record_touch(list.history[k], rows.row[kOverlap][l], s.normal_force, b.time, b.record_dt);
    const Vec3 f = rows.vec3(kOnI, l);
    fo[i] += f, fo[j] -= f;
    to[i] += rows.vec3(kTorqueI, l), to[j] -= rows.vec3(kTorqueJ, l);
    sums.friction += rows.row[kFrictionWork][l], sums.viscous += rows.row[kViscousWork][l], sums.elastic += rows.row[kElastic][l];
    sums.virial += rows.vec3(kVirial, l);
  }
}

#ifdef SHEARPERM_X86_LEVELS
/// Rows r, r + 1, r + 2 of `rows`: the three components of the 3-vectors at `v[0..7]` (three packed
/// doubles each), by eight masked loads and a transpose in registers.
__attribute__((target("arch=x86-64-v4"))) inline void transpose_vec3(const double* const v[8], Rows<8>& rows, int r) {
  __m512d pair[4];  // lanes 2q and 2q + 1: [x y z 0 | x y z 0]
  for (int q = 0; q < 4; ++q) {
    // the second vector into elements 4-6: a masked load reads (and may fault on) only its
    // elements, so its base may lie four doubles before the vector (as an address, not a pointer)
    const auto base = reinterpret_cast<const void*>(reinterpret_cast<std::uintptr_t>(v[2 * q + 1]) - 4 * sizeof(double));
    pair[q] = _mm512_mask_loadu_pd(_mm512_maskz_loadu_pd(0x07, v[2 * q]), 0x70, base);
  }
  const __m512i xy = _mm512_set_epi64(13, 9, 5, 1, 12, 8, 4, 0), zz = _mm512_set_epi64(15, 11, 7, 3, 14, 10, 6, 2);
  const __m512d xy_low = _mm512_permutex2var_pd(pair[0], xy, pair[1]), xy_high = _mm512_permutex2var_pd(pair[2], xy, pair[3]);  // [x0-3 y0-3], [x4-7 y4-7]
  const __m512d z_low = _mm512_permutex2var_pd(pair[0], zz, pair[1]), z_high = _mm512_permutex2var_pd(pair[2], zz, pair[3]);
  const __m512i low = _mm512_set_epi64(11, 10, 9, 8, 3, 2, 1, 0), high = _mm512_set_epi64(15, 14, 13, 12, 7, 6, 5, 4);
  _mm512_store_pd(rows.row[r], _mm512_permutex2var_pd(xy_low, low, xy_high));
  _mm512_store_pd(rows.row[r + 1], _mm512_permutex2var_pd(xy_low, high, xy_high));
  _mm512_store_pd(rows.row[r + 2], _mm512_permutex2var_pd(z_low, low, z_high));
}

/// out[f][l] = in[l][f]: an 8 x 8 transpose of doubles in registers (24 shuffles).
__attribute__((target("arch=x86-64-v4"))) inline void transpose8(const __m512d in[8], __m512d out[8]) {
  __m512d b[8], c[8];
  for (int q = 0; q < 4; ++q)  // b[2q]: elements 0, 2, 4, 6 of rows 2q and 2q + 1 interleaved; b[2q + 1]: 1, 3, 5, 7
    b[2 * q] = _mm512_maskz_unpacklo_pd(0xff, in[2 * q], in[2 * q + 1]), b[2 * q + 1] = _mm512_maskz_unpackhi_pd(0xff, in[2 * q], in[2 * q + 1]);
  const __m512i first = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0), second = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
  for (int h = 0; h < 2; ++h)  // rows 4h .. 4h + 3: c[4h + 2 odd + s] holds elements 2s + odd (low half) and 2s + odd + 4 (high)
    for (int odd = 0; odd < 2; ++odd) {
      c[4 * h + 2 * odd] = _mm512_permutex2var_pd(b[4 * h + odd], first, b[4 * h + 2 + odd]);
      c[4 * h + 2 * odd + 1] = _mm512_permutex2var_pd(b[4 * h + odd], second, b[4 * h + 2 + odd]);
    }
  const __m512i low = _mm512_set_epi64(11, 10, 9, 8, 3, 2, 1, 0), high = _mm512_set_epi64(15, 14, 13, 12, 7, 6, 5, 4);
  for (int f = 0; f < 8; ++f) {
    const int odd = f % 2, s = (f % 4) / 2;
    out[f] = _mm512_permutex2var_pd(c[2 * odd + s], f < 4 ? low : high, c[4 + 2 * odd + s]);
  }
}

/// Rows r .. r + fields - 1 of `rows`: the first `fields` (≤ 8) doubles at `v[0..7]`, by eight
/// masked loads and a transpose.
__attribute__((target("arch=x86-64-v4"))) inline void transpose_fields(const double* const v[8], int fields, Rows<8>& rows, int r) {
  const auto mask = static_cast<__mmask8>((1u << fields) - 1);
  __m512d in[8], out[8];
  for (int l = 0; l < 8; ++l) in[l] = _mm512_maskz_loadu_pd(mask, v[l]);
  transpose8(in, out);
  for (int f = 0; f < fields; ++f) _mm512_store_pd(rows.row[r + f], out[f]);
}

/// stage_inputs at AVX-512: the grains' 3-vectors and the contact states' doubles transposed in
/// registers; radii, masses, pair parameters, flags and branches pair by pair. The same numbers
/// in the same rows.
__attribute__((target("arch=x86-64-v4"))) void stage_inputs_x8(const PairBatch& b, const TouchingPairs& t, std::size_t start, int count,
                                                               Rows<8>& rows) {
  const Particles& p = *b.particles;
  const NeighbourList& list = *b.list;
  const bool with_tr = !list.tr.empty();
  std::size_t pair[8], first[8], second[8];
  for (int l = 0; l < 8; ++l) {
    pair[l] = t.pair[start + static_cast<std::size_t>(std::min(l, count - 1))];
    first[l] = static_cast<std::size_t>(list.pairs[pair[l]].i), second[l] = static_cast<std::size_t>(list.pairs[pair[l]].j);
  }
  const double* v[8];
  const struct {
    const std::vector<Vec3>& of;
    const std::size_t* grain;
    int row;
  } vectors[] = {{p.position, first, kXi}, {p.velocity, first, kVi}, {p.angular_velocity, first, kWi}, {p.velocity, second, kVj},
                 {p.angular_velocity, second, kWj}};
  for (const auto& x : vectors) {
    for (int l = 0; l < 8; ++l) v[l] = x.of[x.grain[l]].data();
    transpose_vec3(v, rows, x.row);
  }
  // ContactState: tangential force (3), its energy, the normal force: five doubles from its start
  static_assert(offsetof(ContactState, tangential_energy) == 3 * sizeof(double) && offsetof(ContactState, normal_force) == 4 * sizeof(double),
                "ContactState's doubles in the rows' order");
  static_assert(kTangentialEnergy == kTangential + 3 && kNormalForce == kTangential + 4, "rows in ContactState's order");
  for (int l = 0; l < 8; ++l) v[l] = list.state[pair[l]].tangential_force.data();
  transpose_fields(v, 5, rows, kTangential);
  if (with_tr) {  // the axis (3), T*, T**, the last N: six doubles from the axis
    static_assert(offsetof(ThorntonRandallState, turning_load) == offsetof(ThorntonRandallState, axis) + 3 * sizeof(double) &&
                      offsetof(ThorntonRandallState, previous_normal) == offsetof(ThorntonRandallState, axis) + 5 * sizeof(double),
                  "ThorntonRandallState's doubles in the rows' order");
    static_assert(kTurningLoad == kAxis + 3 && kPreviousNormal == kAxis + 5, "rows in ThorntonRandallState's order");
    for (int l = 0; l < 8; ++l) v[l] = list.tr[pair[l]].axis.data();
    transpose_fields(v, 6, rows, kAxis);
  }
  for (int l = 0; l < 8; ++l) {
    const std::size_t i = first[l], j = second[l];
    rows.put(kRi, l, p.radius[i]), rows.put(kRj, l, p.radius[j]), rows.put(kMi, l, p.mass[i]), rows.put(kMj, l, p.mass[j]);
    const PairParameters& pp = b.mixed[static_cast<std::size_t>(p.material[i]) * b.materials + static_cast<std::size_t>(p.material[j])];
    rows.put(kEStar, l, pp.e_star), rows.put(kGStar, l, pp.g_star), rows.put(kFriction, l, pp.friction), rows.put(kDamping, l, pp.damping);
    rows.put(kSliding, l, list.state[pair[l]].sliding ? 1.0 : 0.0);
    if (with_tr) rows.put(kBranch, l, static_cast<double>(list.tr[pair[l]].branch));
  }
}
#endif

/// Pass 2 for W lanes: the touching pairs [start, start + count) of `t` (count ≤ W; the lanes past
/// count repeat the last pair and are not written back).
template <int W>
SHEARPERM_LANE_INLINE void step_block(const PairBatch& b, const TouchingPairs& t, std::size_t start, int count, PairSums& sums) {
  using R = Lanes<W>;
  using V = LaneVec3<R>;
  NeighbourList& list = *b.list;
  const bool with_tr = !list.tr.empty();
  Rows<W> rows;
#ifdef SHEARPERM_X86_LEVELS
  if constexpr (W == 8) stage_inputs_x8(b, t, start, count, rows);
  else stage_inputs<W>(b, t, start, count, rows);
#else
  stage_inputs<W>(b, t, start, count, rows);
#endif
  const V xi = rows.vec(kXi), d{load_lanes<W>(&t.dx[start]), load_lanes<W>(&t.dy[start]), load_lanes<W>(&t.dz[start])};
  const R ri = rows.lanes(kRi), rj = rows.lanes(kRj), mi = rows.lanes(kMi), mj = rows.lanes(kMj);
  ContactStateOf<R> st;
  st.tangential_force = rows.vec(kTangential), st.tangential_energy = rows.lanes(kTangentialEnergy);
  st.normal_force = rows.lanes(kNormalForce), st.sliding = rows.lanes(kSliding) > 0.0, st.touching = true_mask<R>();
  ThorntonRandallStateOf<R> tr;
  if (with_tr)
    tr = {rows.lanes(kBranch), rows.vec(kAxis), rows.lanes(kTurningLoad), rows.lanes(kTurningUnload), rows.lanes(kPreviousNormal)};
  // the one-pair loop's geometry: j's centre at x_i + d, the branch taken back from the two
  const ContactGeometryOf<R> g = sphere_sphere<R>(xi, ri, xi + d, rj);
  const ContactInputsOf<R> in{g,
                              relative_velocity(rows.vec(kVi), rows.vec(kWi), g.arm_i, rows.vec(kVj), rows.vec(kWj), g.arm_j),
                              2.0 * reduced(ri, rj),
                              b.reduced_damping_mass ? reduced(mi, mj) : min_of(mi, mj),
                              {rows.lanes(kEStar), rows.lanes(kGStar), rows.lanes(kFriction), rows.lanes(kDamping)},
                              b.ds_dt,
                              b.tangential,
                              b.damping};
  const ContactForceOf<R> cf = contact_force<R>(in, st, with_tr ? &tr : nullptr);
  // stage the outputs (over the inputs), then write them back pair by pair, in list order
  rows.store(kOnI, cf.on_i), rows.store(kTorqueI, g.arm_i.cross(cf.on_i)), rows.store(kTorqueJ, g.arm_j.cross(cf.on_i));
  rows.store(kVirial, affine_term(d, g.normal, cf.hertz_force, st.tangential_force)), rows.store(kOverlap, g.overlap);
  rows.store(kFrictionWork, cf.friction_work), rows.store(kViscousWork, cf.viscous_work), rows.store(kElastic, cf.elastic_energy);
  rows.store(kTangential, st.tangential_force), rows.store(kTangentialEnergy, st.tangential_energy);
  rows.store(kNormalForce, st.normal_force), rows.store(kSliding, select(st.sliding, R(1.0), R(0.0)));
  if (with_tr) {
    rows.store(kBranch, tr.branch), rows.store(kAxis, tr.axis);
    rows.store(kTurningLoad, tr.turning_load), rows.store(kTurningUnload, tr.turning_unload), rows.store(kPreviousNormal, tr.previous_normal);
  }
  write_back<W>(b, t, start, count, rows, sums);
}

template <int W>
SHEARPERM_LANE_INLINE void pair_contacts(const PairBatch& b, PairSums& sums) {
  TouchingPairs& touching = *b.touching;
#ifdef SHEARPERM_X86_LEVELS
  if constexpr (W == 8) gather_touching_x8(b, touching);
  else gather_touching(b, touching);
#else
  gather_touching(b, touching);
#endif
  const std::size_t n = touching.count;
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
#ifdef SHEARPERM_X86_LEVELS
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
