#pragma once
// The number types the contact laws are written for (contact_law.hpp and its sub-models): `double`
// for one contact at a time, and Lanes<W> for W contacts at a time, a GCC vector of W doubles that
// the compiler maps onto whatever the calling function is compiled for (an AVX-512 register holds 8
// doubles, AVX2's 4, SSE2's 2; contact_lanes.cpp compiles one kernel per level). A law
// is written once as a template on its number type R, with branches as select(mask, a, b): for
// double the mask is a bool and select a plain `?:`, so the one-contact instantiation computes what
// the law computed before it was a template, bit for bit.
//
// Also here: LaneVec3<R>, the 3-vector of lanes (Eigen's Vec3 for double), and cube_root, which for
// lanes is computed without any library call (vector_cube_root). Nothing here throws.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "dem/vec.hpp"

namespace shearperm::dem {

#define SHEARPERM_LANE_INLINE [[gnu::always_inline]] inline

/// The instruction-set level a vector kernel runs at (contact_lanes.hpp): SSE2 (every x86-64),
/// AVX2 with FMA (x86-64-v3), AVX-512 (x86-64-v4), or the best this CPU runs.
enum class LaneIsa { automatic, sse2, avx2, avx512 };

template <int W>
struct LaneMask;

/// GCC vectors of W doubles and of W 64-bit integers (spelled out per W: GCC does not take a
/// vector_size that depends on a template parameter).
template <int W>
struct RawLanes;
#define SHEARPERM_RAW_LANES(w)                                           \
  template <>                                                          \
  struct RawLanes<w> {                                                 \
    typedef double Real __attribute__((vector_size(8 * w)));           \
    typedef std::int64_t Int __attribute__((vector_size(8 * w)));      \
  };
SHEARPERM_RAW_LANES(2)
SHEARPERM_RAW_LANES(4)
SHEARPERM_RAW_LANES(8)
#undef SHEARPERM_RAW_LANES

/// W doubles, operated on together.
template <int W>
struct Lanes {
  using Raw = typename RawLanes<W>::Real;
  using RawInt = typename RawLanes<W>::Int;
  Raw v;

  Lanes() = default;
  SHEARPERM_LANE_INLINE Lanes(double x) : v(Raw{} + x) {}  // every lane x (implicit, as a double literal is)
  SHEARPERM_LANE_INLINE static Lanes of(Raw r) {
    Lanes l;
    l.v = r;
    return l;
  }
  SHEARPERM_LANE_INLINE double operator[](int lane) const { return v[lane]; }
  SHEARPERM_LANE_INLINE void set(int lane, double x) { v[lane] = x; }
};

/// Which lanes a condition holds in (all bits set or clear per lane, as the comparisons give).
template <int W>
struct LaneMask {
  typename Lanes<W>::RawInt bits;
};

template <class R>
struct IsLanes : std::false_type {};
template <int W>
struct IsLanes<Lanes<W>> : std::true_type {};

#define SHEARPERM_LANE_BINARY(op)                                                                                        \
  template <int W>                                                                                                      \
  SHEARPERM_LANE_INLINE Lanes<W> operator op(Lanes<W> a, Lanes<W> b) { return Lanes<W>::of(a.v op b.v); }              \
  template <int W>                                                                                                      \
  SHEARPERM_LANE_INLINE Lanes<W> operator op(double a, Lanes<W> b) { return Lanes<W>::of(a op b.v); }                  \
  template <int W>                                                                                                      \
  SHEARPERM_LANE_INLINE Lanes<W> operator op(Lanes<W> a, double b) { return Lanes<W>::of(a.v op b); }                  \
  template <int W>                                                                                                      \
  SHEARPERM_LANE_INLINE Lanes<W>& operator op##=(Lanes<W>& a, Lanes<W> b) { return a = a op b; }
SHEARPERM_LANE_BINARY(+)
SHEARPERM_LANE_BINARY(-)
SHEARPERM_LANE_BINARY(*)
SHEARPERM_LANE_BINARY(/)
#undef SHEARPERM_LANE_BINARY

template <int W>
SHEARPERM_LANE_INLINE Lanes<W> operator-(Lanes<W> a) { return Lanes<W>::of(-a.v); }

#define SHEARPERM_LANE_COMPARE(op)                                                                                        \
  template <int W>                                                                                                       \
  SHEARPERM_LANE_INLINE LaneMask<W> operator op(Lanes<W> a, Lanes<W> b) { return {a.v op b.v}; }                        \
  template <int W>                                                                                                       \
  SHEARPERM_LANE_INLINE LaneMask<W> operator op(Lanes<W> a, double b) { return {a.v op b}; }
SHEARPERM_LANE_COMPARE(<)
SHEARPERM_LANE_COMPARE(<=)
SHEARPERM_LANE_COMPARE(>)
SHEARPERM_LANE_COMPARE(>=)
SHEARPERM_LANE_COMPARE(==)
#undef SHEARPERM_LANE_COMPARE

template <int W>
SHEARPERM_LANE_INLINE LaneMask<W> operator&&(LaneMask<W> a, LaneMask<W> b) { return {a.bits & b.bits}; }
template <int W>
SHEARPERM_LANE_INLINE LaneMask<W> operator||(LaneMask<W> a, LaneMask<W> b) { return {a.bits | b.bits}; }
template <int W>
SHEARPERM_LANE_INLINE LaneMask<W> operator!(LaneMask<W> a) { return {~a.bits}; }

/// The mask type of a number type: bool for double.
template <class R>
struct MaskOfT {
  using type = bool;
};
template <int W>
struct MaskOfT<Lanes<W>> {
  using type = LaneMask<W>;
};
template <class R>
using MaskOf = typename MaskOfT<R>::type;

/// A mask true in every lane.
template <class R>
SHEARPERM_LANE_INLINE MaskOf<R> true_mask() {
  if constexpr (IsLanes<R>::value) return R(0.0) == 0.0;
  else return true;
}

// ---- select, min, max, square root, any / all: one overload per number type ---------------------

SHEARPERM_LANE_INLINE double select(bool m, double a, double b) { return m ? a : b; }
template <int W>
SHEARPERM_LANE_INLINE Lanes<W> select(LaneMask<W> m, Lanes<W> a, Lanes<W> b) {
  return Lanes<W>::of(m.bits ? a.v : b.v);
}
SHEARPERM_LANE_INLINE bool select(bool m, bool a, bool b) { return m ? a : b; }
template <int W>
SHEARPERM_LANE_INLINE LaneMask<W> select(LaneMask<W> m, LaneMask<W> a, LaneMask<W> b) {
  return {(m.bits & a.bits) | (~m.bits & b.bits)};
}

SHEARPERM_LANE_INLINE bool any_of(bool m) { return m; }
SHEARPERM_LANE_INLINE bool all_of(bool m) { return m; }
template <int W>
SHEARPERM_LANE_INLINE bool any_of(LaneMask<W> m) {
  std::int64_t acc = 0;
  for (int l = 0; l < W; ++l) acc |= m.bits[l];
  return acc != 0;
}
template <int W>
SHEARPERM_LANE_INLINE bool all_of(LaneMask<W> m) {
  std::int64_t acc = -1;
  for (int l = 0; l < W; ++l) acc &= m.bits[l];
  return acc != 0;
}

/// std::max's and std::min's rule (the first argument when neither is larger), lane by lane.
SHEARPERM_LANE_INLINE double max_of(double a, double b) { return a < b ? b : a; }
SHEARPERM_LANE_INLINE double min_of(double a, double b) { return b < a ? b : a; }
template <int W>
SHEARPERM_LANE_INLINE Lanes<W> max_of(Lanes<W> a, Lanes<W> b) { return select(a < b, b, a); }
template <int W>
SHEARPERM_LANE_INLINE Lanes<W> min_of(Lanes<W> a, Lanes<W> b) { return select(b < a, b, a); }

SHEARPERM_LANE_INLINE double sqrt_of(double x) { return std::sqrt(x); }
template <int W>
SHEARPERM_LANE_INLINE Lanes<W> sqrt_of(Lanes<W> x) {
  Lanes<W> r;  // lane by lane; the vectoriser turns the loop into one vector square root
  for (int l = 0; l < W; ++l) r.v[l] = __builtin_sqrt(x.v[l]);
  return r;
}

// ---- the cube root ------------------------------------------------------------------------------

/// ∛x of a double: the C library's (cbrt, correctly rounded to within one ulp).
SHEARPERM_LANE_INLINE double cube_root(double x) { return std::cbrt(x); }

/// ∛x for W lanes of x ≥ 0 (finite; 0 gives 0), with no library call and no division:
/// x = m 2^(3q + r) with m ∈ [1, 2) and r ∈ {0, 1, 2}, so ∛x = ∛y 2^q with y = m 2^r ∈ [1, 8).
/// s = y^(-1/3) starts from a quadratic fit of m^(-1/3) on [1, 2) times 2^(-r/3) (relative error
/// < 3.3e-3) and takes three Newton steps on s^-3 = y, s ← s (4 - y s³) / 3, each about squaring
/// the error (2ε²: to ~1e-18 before rounding); c = y s², then one Newton step on c³ = y with
/// 1/(3c²) = s²/3, c ← c - (c³ - y) s² / 3, which takes the rounding of the steps before out.
/// Inputs below 2^-1000 (subnormals included) are scaled by 2^300 first. Its largest error against
/// std::cbrt is held by `CubeRoot.LanesAgreeWithTheLibrary` (over [2^-1074, 2^1023] and [0, 1]).
template <int W>
SHEARPERM_LANE_INLINE Lanes<W> cube_root(Lanes<W> x) {
  using Raw = typename Lanes<W>::Raw;
  using RawInt = typename Lanes<W>::RawInt;
  const LaneMask<W> tiny = x < 0x1p-1000;
  const Lanes<W> scaled = select(tiny, x * 0x1p300, x);  // ∛(x 2^300) = ∛x 2^100
  const RawInt bits = (RawInt)scaled.v;
  const RawInt biased = (bits >> 52) & 0x7ff;
  // the exponent e = biased - 1023 as an exact double, by the 2^52 trick (0 ≤ biased < 2^52)
  const Raw e = ((Raw)(biased | 0x4330000000000000LL) - 0x1p52) - 1023.0;
  // q = floor(e / 3): (e - 1) / 3 lies within 1/3 of q, so rounding it to the nearest integer gives q
  constexpr double kRound = 0x1.8p52;  // adding and taking away 1.5 · 2^52 rounds to an integer
  const Raw q = (((e - 1.0) * (1.0 / 3.0)) + kRound) - kRound;
  const Raw r = e - 3.0 * q;  // 0, 1 or 2
  const Lanes<W> m = Lanes<W>::of((Raw)((bits & 0x000fffffffffffffLL) | 0x3ff0000000000000LL));  // [1, 2)
  const Lanes<W> y = m * Lanes<W>::of(r == 0.0 ? Raw{} + 1.0 : (r == 1.0 ? Raw{} + 2.0 : Raw{} + 4.0));  // exact
  const Lanes<W> two_minus_r3 =
      Lanes<W>::of(r == 0.0 ? Raw{} + 1.0 : (r == 1.0 ? Raw{} + 0.79370052598409974 : Raw{} + 0.62996052494743658));  // 2^(-r/3)
  Lanes<W> s = (1.3791208982806562 + m * (-0.47289412161952277 + m * 0.09056533683526252)) * two_minus_r3;
  for (int step = 0; step < 3; ++step) s = s * (4.0 - y * (s * s * s)) * (1.0 / 3.0);
  Lanes<W> c = y * (s * s);
  c = c - (c * c * c - y) * (s * s) * (1.0 / 3.0);
  // 2^q from its exponent bits: q + 1.5 · 2^52 holds q in its low bits
  const RawInt q_int = (RawInt)(q + kRound) - (RawInt)(Raw{} + kRound);
  const Lanes<W> root = c * Lanes<W>::of((Raw)((q_int + 1023) << 52));
  const Lanes<W> unscaled = select(tiny, root * 0x1p-100, root);
  return select(x == 0.0, Lanes<W>(0.0), unscaled);
}

// ---- 3-vectors of lanes -------------------------------------------------------------------------

/// A 3-vector of number type R, with the members of Eigen's Vector3d that the laws use.
template <class R>
struct LaneVec3 {
  R x, y, z;
  SHEARPERM_LANE_INLINE static LaneVec3 Zero() { return {R(0.0), R(0.0), R(0.0)}; }
  SHEARPERM_LANE_INLINE R dot(const LaneVec3& b) const { return x * b.x + y * b.y + z * b.z; }
  SHEARPERM_LANE_INLINE R squaredNorm() const { return x * x + y * y + z * z; }
  SHEARPERM_LANE_INLINE LaneVec3 cross(const LaneVec3& b) const { return {y * b.z - z * b.y, z * b.x - x * b.z, x * b.y - y * b.x}; }
  SHEARPERM_LANE_INLINE LaneVec3 operator-() const { return {-x, -y, -z}; }
  SHEARPERM_LANE_INLINE LaneVec3& operator+=(const LaneVec3& b) { return *this = {x + b.x, y + b.y, z + b.z}; }
};
template <class R>
SHEARPERM_LANE_INLINE LaneVec3<R> operator+(const LaneVec3<R>& a, const LaneVec3<R>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class R>
SHEARPERM_LANE_INLINE LaneVec3<R> operator-(const LaneVec3<R>& a, const LaneVec3<R>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class R>
SHEARPERM_LANE_INLINE LaneVec3<R> operator*(const R& s, const LaneVec3<R>& a) { return {s * a.x, s * a.y, s * a.z}; }
template <class R>
SHEARPERM_LANE_INLINE LaneVec3<R> operator*(const LaneVec3<R>& a, const R& s) { return {a.x * s, a.y * s, a.z * s}; }
template <class R>
SHEARPERM_LANE_INLINE LaneVec3<R> operator/(const LaneVec3<R>& a, const R& s) { return {a.x / s, a.y / s, a.z / s}; }

/// The 3-vector type of a number type: Eigen's for double.
template <class R>
struct Vec3OfT {
  using type = LaneVec3<R>;
};
template <>
struct Vec3OfT<double> {
  using type = Vec3;
};
template <class R>
using Vec3Of = typename Vec3OfT<R>::type;

SHEARPERM_LANE_INLINE Vec3 select(bool m, const Vec3& a, const Vec3& b) { return m ? a : b; }
template <class R, class M>
SHEARPERM_LANE_INLINE LaneVec3<R> select(M m, const LaneVec3<R>& a, const LaneVec3<R>& b) {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}

/// Eigen's normalized(): v / |v|, and v itself when |v| = 0.
SHEARPERM_LANE_INLINE Vec3 normalized(const Vec3& v) { return v.normalized(); }
template <class R>
SHEARPERM_LANE_INLINE LaneVec3<R> normalized(const LaneVec3<R>& v) {
  const R n2 = v.squaredNorm();
  return select(n2 > 0.0, v / sqrt_of(n2), v);
}

}  // namespace shearperm::dem
