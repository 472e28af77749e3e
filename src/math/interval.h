// math/interval: guaranteed enclosures. Interval<T> bounds every value a tape takes over a box of
// inputs; the interval root finder culls with it and certifies monotone spans
// (docs/architecture.md §1).
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <numbers>
#include <ostream>
#include <type_traits>

#include "math/dual.h"

namespace zs {

// ---- outward rounding without touching the rounding mode ----
//
// Every bound is computed in round-to-nearest and then moved outward (docs/architecture.md §1, the interval type): + − × ÷
// and sqrt are correctly rounded (error ≤ ½ ulp), so one ulp outward encloses the exact result.
// Because round-to-nearest is monotone, the widened bounds also enclose what a point evaluation
// (float/double, same operations) computes anywhere inside the box — the property the tests check.
//
// Flush-to-zero (Embree sets FTZ/DAZ on render threads): a result below the smallest normal may be
// flushed to ±0, an error of up to min_normal, and a widened bound that lands on a subnormal is read
// as 0 by the next DAZ instruction. So a bound in (−min_normal, min_normal] never moves by one ulp:
// it moves to ∓min_normal, which survives FTZ/DAZ and encloses anything that was flushed.
namespace interval_detail {

template <class T>
using bits_t = std::conditional_t<sizeof(T) == 4, uint32_t, uint64_t>;

/// The next representable number below x (one ulp), or −min_normal near zero; ±inf and NaN stay.
/// +inf moves to the largest finite number: an overflowed lower bound may stand for a finite value.
template <std::floating_point T>
inline T down(T x) {
  constexpr T tiny = std::numeric_limits<T>::min();
  if (!(x > -std::numeric_limits<T>::infinity())) return x;  // −inf or NaN
  if (x > tiny) return std::bit_cast<T>(std::bit_cast<bits_t<T>>(x) - 1);
  if (x > -tiny) return -tiny;
  return std::bit_cast<T>(std::bit_cast<bits_t<T>>(x) + 1);  // x ≤ −min_normal: more negative
}

/// The next representable number above x (one ulp), or +min_normal near zero; ±inf and NaN stay.
template <std::floating_point T>
inline T up(T x) {
  constexpr T tiny = std::numeric_limits<T>::min();
  if (!(x < std::numeric_limits<T>::infinity())) return x;  // +inf or NaN
  if (x < -tiny) return std::bit_cast<T>(std::bit_cast<bits_t<T>>(x) - 1);
  if (x < tiny) return tiny;
  return std::bit_cast<T>(std::bit_cast<bits_t<T>>(x) + 1);
}

/// Outward by `ulps` steps.
template <std::floating_point T>
inline T down(T x, int ulps) {
  for (int i = 0; i < ulps; ++i) x = down(x);
  return x;
}
template <std::floating_point T>
inline T up(T x, int ulps) {
  for (int i = 0; i < ulps; ++i) x = up(x);
  return x;
}

/// Widening for results of libm transcendentals. glibc does not round them correctly; its manual
/// promises only "within a few ulp" (on x86-64 its measured maxima for sin, cos, tan, asin, acos,
/// atan, atan2, exp, log and pow are 1–2 ulp). A bound computed by libm may be off by that much,
/// and so may the point evaluation we must enclose, in the other direction: 2 × 2 = 4 ulp.
inline constexpr int libm_ulps = 4;

/// The product with 0·±inf taken as 0: the limit of products of finite numbers approaching
/// [0]·[±inf] is 0, and a bound must not turn into NaN (IEEE 1788 does the same).
template <std::floating_point T>
constexpr T mul0(T a, T b) {
  return (a == T(0) || b == T(0)) ? T(0) : a * b;
}

}  // namespace interval_detail

/// A closed interval [lo, hi] enclosing the values a function takes over a box.
///
/// Undefined points (sqrt or log of a negative number, asin outside [−1, 1], 0/0, …) evaluate to
/// NaN at a point; an interval encloses the values at the *defined* points only (the box is
/// clipped to the domain), because NaN is never a root for any strategy. `maybe_nan` records that
/// some point of the box may be undefined: min and max then also enclose the other operand, since
/// point min/max pass a NaN second operand over (zs::min(a, NaN) = a). An empty interval (NaN, NaN)
/// means no point of the box is defined. A NaN never appears in only one bound: indeterminate
/// bounds (∞ − ∞) become the infinite one, so such a result claims no sign.
template <std::floating_point T>
struct Interval {
  T lo;            ///< lower bound (NaN for the empty interval)
  T hi;            ///< upper bound (NaN for the empty interval)
  bool maybe_nan;  ///< some point of the box may evaluate to NaN

  /// Uninitialised, like a built-in number, so scratch arrays cost nothing.
  Interval() = default;
  /// The point interval [c, c] (a constant); NaN gives the empty interval.
  constexpr Interval(T c) : lo(c), hi(c), maybe_nan(c != c) {}  // NOLINT: implicit on purpose
  /// [l, h] as given.
  constexpr Interval(T l, T h, bool may_be_nan = false) : lo(l), hi(h), maybe_nan(may_be_nan) {}

  static constexpr Interval empty() {
    return {std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::quiet_NaN(), true};
  }
  static constexpr Interval entire(bool may_be_nan = false) {
    return {-std::numeric_limits<T>::infinity(), std::numeric_limits<T>::infinity(), may_be_nan};
  }
  /// The smallest T-interval containing the double interval [l, h] (rounded outward).
  static Interval enclosing(double l, double h) {
    if constexpr (std::is_same_v<T, double>) {
      return {l, h};
    } else {
      T a = static_cast<T>(l), b = static_cast<T>(h);
      if (static_cast<double>(a) > l) a = interval_detail::down(a);
      if (static_cast<double>(b) < h) b = interval_detail::up(b);
      return {a, b};
    }
  }

  constexpr bool is_empty() const { return lo != lo; }
  /// Whether x lies in [lo, hi].
  constexpr bool contains(T x) const { return lo <= x && x <= hi; }
  /// Whether every defined value is > 0 or every one is < 0 (empty: vacuously true).
  constexpr bool excludes_zero() const { return is_empty() || lo > T(0) || hi < T(0); }
  constexpr T width() const { return hi - lo; }

  friend std::ostream& operator<<(std::ostream& os, const Interval& x) {
    os << '[' << x.lo << ", " << x.hi << ']';
    if (x.maybe_nan) os << "?";
    return os;
  }
};

template <class T>
struct scalar_of<Interval<T>> {
  using type = T;
};

/// An upper bound of the values (the value the tape's `smin` tests k by): value_of(k) > 0 means
/// some k may be positive, and the blended formula — which then encloses min(a, b) too — is used.
template <std::floating_point T>
constexpr T value_of(const Interval<T>& x) {
  return x.hi;
}

namespace interval_detail {

/// [lo, hi] widened by `ulps` each way; a NaN bound (an indeterminate form) becomes infinite.
template <std::floating_point T>
inline Interval<T> out(T lo, T hi, bool maybe_nan, int ulps = 1) {
  constexpr T inf = std::numeric_limits<T>::infinity();
  lo = lo != lo ? -inf : down(lo, ulps);
  hi = hi != hi ? inf : up(hi, ulps);
  return {lo, hi, maybe_nan};
}

/// As `out`, for functions whose values are never negative (|x|, √x, x², exp): the lower bound
/// stops at 0, which still encloses a flushed or underflowed +0.
template <std::floating_point T>
inline Interval<T> out_nonneg(T lo, T hi, bool maybe_nan, int ulps = 1) {
  Interval<T> r = out(lo, hi, maybe_nan, ulps);
  r.lo = std::max(r.lo, T(0));
  return r;
}

template <std::floating_point T>
constexpr T min4(T a, T b, T c, T d) {
  return std::min(std::min(a, b), std::min(c, d));
}
template <std::floating_point T>
constexpr T max4(T a, T b, T c, T d) {
  return std::max(std::max(a, b), std::max(c, d));
}

/// The hull of two intervals (an empty one is ignored).
template <std::floating_point T>
inline Interval<T> hull(const Interval<T>& a, const Interval<T>& b) {
  if (a.is_empty()) return {b.lo, b.hi, b.maybe_nan || a.maybe_nan};
  if (b.is_empty()) return {a.lo, a.hi, a.maybe_nan || b.maybe_nan};
  return {std::min(a.lo, b.lo), std::max(a.hi, b.hi), a.maybe_nan || b.maybe_nan};
}

/// x^n for x ≥ 0 by the squaring chain of zs::ipow, each product rounded `dir` (−1 down, +1 up):
/// the same chain as the point evaluation, so each point value lies between the two chains.
template <std::floating_point T>
inline T ipow_directed(T x, unsigned m, int dir) {
  auto step = [dir](T v) { return dir < 0 ? std::max(T(0), down(v)) : up(v); };
  while ((m & 1u) == 0u) {
    x = step(x * x);
    m >>= 1;
  }
  T r = x;
  m >>= 1;
  while (m != 0u) {
    x = step(x * x);
    if (m & 1u) r = step(r * x);
    m >>= 1;
  }
  return r;
}

/// std::pow(x, c) over x ∈ [l, h] ⊆ [0, ∞] for a constant c ≠ 0: monotone in x.
template <std::floating_point T>
inline Interval<T> pow_nonneg(T l, T h, T c) {
  const T pl = std::pow(l, c), ph = std::pow(h, c);
  return c > T(0) ? out_nonneg(pl, ph, false, libm_ulps) : out_nonneg(ph, pl, false, libm_ulps);
}

/// Whether [lo, hi] may contain a point phase + k·period (k integer). Decided in double with a
/// margin that covers the rounding of the reduction, so a doubtful case answers yes (which only
/// loosens the enclosure).
inline bool may_contain_point(double lo, double hi, double phase, double period) {
  const double margin = 1e-12 * (1.0 + std::abs(lo) + std::abs(hi));
  const double a = (lo - phase) / period - margin;
  const double b = (hi - phase) / period + margin;
  return std::floor(b) >= std::ceil(a);
}

}  // namespace interval_detail

// ---- arithmetic ----

template <std::floating_point T>
inline Interval<T> operator-(const Interval<T>& a) {
  return {-a.hi, -a.lo, a.maybe_nan};
}
template <std::floating_point T>
inline Interval<T> operator+(const Interval<T>& a) {
  return a;
}

template <std::floating_point T>
inline Interval<T> operator+(const Interval<T>& a, const Interval<T>& b) {
  if (a.is_empty() || b.is_empty()) return Interval<T>::empty();
  return interval_detail::out(a.lo + b.lo, a.hi + b.hi, a.maybe_nan || b.maybe_nan);
}
template <std::floating_point T>
inline Interval<T> operator-(const Interval<T>& a, const Interval<T>& b) {
  if (a.is_empty() || b.is_empty()) return Interval<T>::empty();
  return interval_detail::out(a.lo - b.hi, a.hi - b.lo, a.maybe_nan || b.maybe_nan);
}

/// x² over a: never negative, unlike a·a of two independent intervals.
template <std::floating_point T>
inline Interval<T> sqr(const Interval<T>& a) {
  if (a.is_empty()) return a;
  const T l2 = a.lo * a.lo, h2 = a.hi * a.hi;
  if (a.lo >= T(0)) return interval_detail::out_nonneg(l2, h2, a.maybe_nan);
  if (a.hi <= T(0)) return interval_detail::out_nonneg(h2, l2, a.maybe_nan);
  return interval_detail::out_nonneg(T(0), std::max(l2, h2), a.maybe_nan);
}

/// The product. When both operands are the same object (the tape's x² is `a * a`, and a MUL whose
/// operands are one slot), the factors are not independent and the result is sqr(a).
template <std::floating_point T>
inline Interval<T> operator*(const Interval<T>& a, const Interval<T>& b) {
  if (&a == &b) return sqr(a);
  if (a.is_empty() || b.is_empty()) return Interval<T>::empty();
  using interval_detail::mul0;
  const T p1 = mul0(a.lo, b.lo), p2 = mul0(a.lo, b.hi), p3 = mul0(a.hi, b.lo),
          p4 = mul0(a.hi, b.hi);
  return interval_detail::out(interval_detail::min4(p1, p2, p3, p4),
                              interval_detail::max4(p1, p2, p3, p4), a.maybe_nan || b.maybe_nan);
}

/// The quotient. A divisor containing 0 in its interior gives the whole line (the hull of the two
/// half-lines); a divisor ending at 0 gives a half-line (signed zeros are not tracked: a point
/// divisor −0 inside [0, h] is a pole, not a root). 0/0 points are undefined (maybe_nan).
template <std::floating_point T>
inline Interval<T> operator/(const Interval<T>& a, const Interval<T>& b) {
  if (a.is_empty() || b.is_empty()) return Interval<T>::empty();
  constexpr T inf = std::numeric_limits<T>::infinity();
  const bool nan = a.maybe_nan || b.maybe_nan;
  if (b.lo > T(0) || b.hi < T(0)) {
    const T q1 = a.lo / b.lo, q2 = a.lo / b.hi, q3 = a.hi / b.lo, q4 = a.hi / b.hi;
    if (q1 != q1 || q2 != q2 || q3 != q3 || q4 != q4) return Interval<T>::entire(nan);  // ∞/∞
    return interval_detail::out(interval_detail::min4(q1, q2, q3, q4),
                                interval_detail::max4(q1, q2, q3, q4), nan);
  }
  const bool zero_over_zero = a.contains(T(0));
  if (b.lo == T(0) && b.hi == T(0)) return Interval<T>::entire(nan || zero_over_zero);
  if (b.lo < T(0) && b.hi > T(0)) return Interval<T>::entire(nan || zero_over_zero);
  if (b.hi == T(0)) return -(a / Interval<T>(-b.hi, -b.lo, b.maybe_nan));
  // b = [0, h], h > 0: a/(0, h] is a half-line or, when a straddles 0, everything.
  const bool n = nan || zero_over_zero;
  if (a.lo > T(0)) return {interval_detail::down(a.lo / b.hi), inf, n};
  if (a.hi < T(0)) return {-inf, interval_detail::up(a.hi / b.hi), n};
  if (a.lo == T(0) && a.hi == T(0)) return {T(0), T(0), true};
  if (a.lo == T(0)) return {T(0), inf, n};
  if (a.hi == T(0)) return {-inf, T(0), n};
  return Interval<T>::entire(n);
}

// Mixed forms, so templated code may write 2.0 * x or x / 4.0 for Interval as for Dual.
template <std::floating_point T>
inline Interval<T> operator+(const Interval<T>& a, std::type_identity_t<T> b) {
  return a + Interval<T>(b);
}
template <std::floating_point T>
inline Interval<T> operator+(std::type_identity_t<T> a, const Interval<T>& b) {
  return Interval<T>(a) + b;
}
template <std::floating_point T>
inline Interval<T> operator-(const Interval<T>& a, std::type_identity_t<T> b) {
  return a - Interval<T>(b);
}
template <std::floating_point T>
inline Interval<T> operator-(std::type_identity_t<T> a, const Interval<T>& b) {
  return Interval<T>(a) - b;
}
template <std::floating_point T>
inline Interval<T> operator*(const Interval<T>& a, std::type_identity_t<T> b) {
  return a * Interval<T>(b);
}
template <std::floating_point T>
inline Interval<T> operator*(std::type_identity_t<T> a, const Interval<T>& b) {
  return Interval<T>(a) * b;
}
template <std::floating_point T>
inline Interval<T> operator/(const Interval<T>& a, std::type_identity_t<T> b) {
  return a / Interval<T>(b);
}
template <std::floating_point T>
inline Interval<T> operator/(std::type_identity_t<T> a, const Interval<T>& b) {
  return Interval<T>(a) / b;
}

// ---- the function set of math/dual.h, for intervals ----

/// √x over the non-negative part of a (negative points are undefined).
template <std::floating_point T>
inline Interval<T> sqrt(const Interval<T>& a) {
  if (a.is_empty() || a.hi < T(0)) return Interval<T>::empty();
  const bool clipped = a.lo < T(0);
  const T l = clipped ? T(0) : a.lo;
  return interval_detail::out_nonneg(std::sqrt(l), std::sqrt(a.hi), a.maybe_nan || clipped);
}

template <std::floating_point T>
inline Interval<T> abs(const Interval<T>& a) {
  if (a.is_empty() || a.lo >= T(0)) return a;
  if (a.hi <= T(0)) return -a;
  return {T(0), std::max(-a.lo, a.hi), a.maybe_nan};
}

/// sign is monotone: [sign(lo), sign(hi)], exact.
template <std::floating_point T>
inline Interval<T> sign(const Interval<T>& a) {
  if (a.is_empty()) return a;
  return {sign(a.lo), sign(a.hi), a.maybe_nan};
}

/// min as the point version computes it (b < a ? b : a): a NaN b yields a, a NaN a yields NaN.
template <std::floating_point T>
inline Interval<T> min(const Interval<T>& a, const Interval<T>& b) {
  if (a.is_empty()) return a;
  if (b.is_empty()) return {a.lo, a.hi, a.maybe_nan};
  Interval<T> r{std::min(a.lo, b.lo), std::min(a.hi, b.hi), a.maybe_nan};
  if (b.maybe_nan) r.hi = a.hi;  // where b is NaN the result is a
  return r;
}
/// max as the point version computes it (a < b ? b : a).
template <std::floating_point T>
inline Interval<T> max(const Interval<T>& a, const Interval<T>& b) {
  if (a.is_empty()) return a;
  if (b.is_empty()) return {a.lo, a.hi, a.maybe_nan};
  Interval<T> r{std::max(a.lo, b.lo), std::max(a.hi, b.hi), a.maybe_nan};
  if (b.maybe_nan) r.lo = a.lo;
  return r;
}

/// floor is monotone and exact.
template <std::floating_point T>
inline Interval<T> floor(const Interval<T>& a) {
  if (a.is_empty()) return a;
  return {std::floor(a.lo), std::floor(a.hi), a.maybe_nan};
}

/// Floored modulo a − b·floor(a/b): the natural extension (which encloses the point evaluation,
/// rounding included), intersected with the range of mod for a one-signed b, widened by the
/// rounding a point evaluation may add (fl(a/b) can round up to the next integer).
template <std::floating_point T>
inline Interval<T> mod(const Interval<T>& a, const Interval<T>& b) {
  const Interval<T> q = floor(a / b);
  Interval<T> r = a - b * q;
  // An overflowing quotient makes the point result ±inf or NaN, outside mod's range.
  if (r.is_empty() || !std::isfinite(q.lo) || !std::isfinite(q.hi)) return r;
  const T slack = T(4) * std::numeric_limits<T>::epsilon() * std::max(std::abs(a.lo), std::abs(a.hi));
  if (b.lo > T(0)) {
    r.lo = std::max(r.lo, interval_detail::down(-slack));
    r.hi = std::min(r.hi, interval_detail::up(b.hi + slack));
  } else if (b.hi < T(0)) {
    r.lo = std::max(r.lo, interval_detail::down(b.lo - slack));
    r.hi = std::min(r.hi, interval_detail::up(slack));
  }
  return r;
}

/// x^n for an integer n, with the point version's squaring chain; even powers are never negative.
template <std::floating_point T>
inline Interval<T> ipow(const Interval<T>& a, int n) {
  if (n == 0) return Interval<T>(T(1));  // x^0 = 1 even at NaN, as zs::ipow
  if (n < 0) return Interval<T>(T(1)) / ipow(a, -n);
  if (a.is_empty()) return a;
  using interval_detail::ipow_directed;
  const unsigned m = static_cast<unsigned>(n);
  auto chain = [m](T x, int dir) {  // x^n for any sign of x, rounded dir
    if (x >= T(0)) return ipow_directed(x, m, dir);
    const T p = ipow_directed(-x, m, (m & 1u) ? -dir : dir);
    return (m & 1u) ? -p : p;
  };
  if ((m & 1u) || a.lo >= T(0)) return {chain(a.lo, -1), chain(a.hi, +1), a.maybe_nan};
  if (a.hi <= T(0)) return {chain(a.hi, -1), chain(a.lo, +1), a.maybe_nan};
  return {T(0), ipow_directed(std::max(-a.lo, a.hi), m, +1), a.maybe_nan};
}

/// a^b as std::pow: x^0 = 1 for every x, 1^y = 1 for every y, a negative base only with an
/// integer exponent (other points are undefined).
template <std::floating_point T>
inline Interval<T> pow(const Interval<T>& a, const Interval<T>& b) {
  using interval_detail::hull;
  using interval_detail::pow_nonneg;
  if (b.is_empty()) return a.contains(T(1)) ? Interval<T>(T(1), T(1), true) : Interval<T>::empty();
  if (a.is_empty()) return b.contains(T(0)) ? Interval<T>(T(1), T(1), true) : Interval<T>::empty();
  const bool nan = a.maybe_nan || b.maybe_nan;
  if (b.lo == b.hi) {
    const T c = b.lo;
    if (c == T(0)) return {T(1), T(1), nan};
    const bool integer = std::floor(c) == c;
    Interval<T> r = Interval<T>::empty();
    if (a.hi >= T(0)) r = pow_nonneg(std::max(a.lo, T(0)), a.hi, c);
    if (a.lo < T(0)) {
      if (integer) {
        // (−x)^c = ±x^c: even c mirrors, odd c negates.
        Interval<T> m = pow_nonneg(std::max(-a.hi, T(0)), -a.lo, c);
        if (std::fmod(c, T(2)) != T(0)) m = -m;
        r = hull(r, m);
      } else {
        r = hull(r, Interval<T>::empty());  // negative base, fractional exponent: undefined
      }
    }
    r.maybe_nan = r.maybe_nan || nan;
    return r;
  }
  // A varying exponent: x^y = e^(y·ln x) is monotone in each of ln x and y, so on the part
  // x ≥ 0 the extremes are at the corners; a negative base adds ±|x|^y at integer y.
  Interval<T> r = Interval<T>::empty();
  auto corners = [&](T l, T h) {
    const T c1 = std::pow(l, b.lo), c2 = std::pow(l, b.hi), c3 = std::pow(h, b.lo),
            c4 = std::pow(h, b.hi);
    return interval_detail::out_nonneg(interval_detail::min4(c1, c2, c3, c4),
                                       interval_detail::max4(c1, c2, c3, c4), false,
                                       interval_detail::libm_ulps);
  };
  if (a.hi >= T(0)) r = corners(std::max(a.lo, T(0)), a.hi);
  if (a.lo < T(0)) {
    const Interval<T> m = corners(std::max(-a.hi, T(0)), -a.lo);
    r = hull(r, Interval<T>(-m.hi, m.hi, true));
  }
  r.maybe_nan = true;  // a non-integer exponent with a negative base, or ∞·0 forms
  return r;
}

template <std::floating_point T>
inline Interval<T> exp(const Interval<T>& a) {
  if (a.is_empty()) return a;
  return interval_detail::out_nonneg(std::exp(a.lo), std::exp(a.hi), a.maybe_nan,
                                     interval_detail::libm_ulps);
}

/// log over the non-negative part: log(0) = −inf is a real lower bound, never a fake finite one.
template <std::floating_point T>
inline Interval<T> log(const Interval<T>& a) {
  if (a.is_empty() || a.hi < T(0)) return Interval<T>::empty();
  const bool clipped = a.lo < T(0);
  const T l = clipped ? T(0) : a.lo;
  return interval_detail::out(std::log(l), std::log(a.hi), a.maybe_nan || clipped,
                              interval_detail::libm_ulps);
}

namespace interval_detail {
/// sin or cos: the end values, with ±1 added where a maximum (at max_at + 2kπ) or a minimum (at
/// min_at + 2kπ) may lie inside.
template <std::floating_point T, class F>
inline Interval<T> periodic(const Interval<T>& a, F f, double max_at, double min_at) {
  if (a.is_empty()) return a;
  constexpr double two_pi = 2 * std::numbers::pi;
  if (!(std::isfinite(a.lo) && std::isfinite(a.hi)) || a.hi - a.lo >= T(two_pi))
    return {T(-1), T(1), a.maybe_nan};
  const T fl = f(a.lo), fh = f(a.hi);
  Interval<T> r = out(std::min(fl, fh), std::max(fl, fh), a.maybe_nan, libm_ulps);
  if (may_contain_point(a.lo, a.hi, max_at, two_pi)) r.hi = T(1);
  if (may_contain_point(a.lo, a.hi, min_at, two_pi)) r.lo = T(-1);
  r.lo = std::max(r.lo, T(-1));
  r.hi = std::min(r.hi, T(1));
  return r;
}
}  // namespace interval_detail

template <std::floating_point T>
inline Interval<T> sin(const Interval<T>& a) {
  return interval_detail::periodic(a, [](T x) { return std::sin(x); }, std::numbers::pi / 2,
                                   -std::numbers::pi / 2);
}
template <std::floating_point T>
inline Interval<T> cos(const Interval<T>& a) {
  return interval_detail::periodic(a, [](T x) { return std::cos(x); }, 0.0, std::numbers::pi);
}
/// tan is increasing between its poles π/2 + kπ; a span that may hold a pole gives everything.
template <std::floating_point T>
inline Interval<T> tan(const Interval<T>& a) {
  if (a.is_empty()) return a;
  if (!(std::isfinite(a.lo) && std::isfinite(a.hi)) || a.hi - a.lo >= T(std::numbers::pi) ||
      interval_detail::may_contain_point(a.lo, a.hi, std::numbers::pi / 2, std::numbers::pi))
    return Interval<T>::entire(a.maybe_nan);
  return interval_detail::out(std::tan(a.lo), std::tan(a.hi), a.maybe_nan,
                              interval_detail::libm_ulps);
}
/// asin over the part of a inside [−1, 1].
template <std::floating_point T>
inline Interval<T> asin(const Interval<T>& a) {
  if (a.is_empty() || a.hi < T(-1) || a.lo > T(1)) return Interval<T>::empty();
  const bool clipped = a.lo < T(-1) || a.hi > T(1);
  return interval_detail::out(std::asin(std::max(a.lo, T(-1))), std::asin(std::min(a.hi, T(1))),
                              a.maybe_nan || clipped, interval_detail::libm_ulps);
}
/// acos (decreasing) over the part of a inside [−1, 1].
template <std::floating_point T>
inline Interval<T> acos(const Interval<T>& a) {
  if (a.is_empty() || a.hi < T(-1) || a.lo > T(1)) return Interval<T>::empty();
  const bool clipped = a.lo < T(-1) || a.hi > T(1);
  return interval_detail::out_nonneg(std::acos(std::min(a.hi, T(1))),
                                     std::acos(std::max(a.lo, T(-1))), a.maybe_nan || clipped,
                                     interval_detail::libm_ulps);
}
template <std::floating_point T>
inline Interval<T> atan(const Interval<T>& a) {
  if (a.is_empty()) return a;
  return interval_detail::out(std::atan(a.lo), std::atan(a.hi), a.maybe_nan,
                              interval_detail::libm_ulps);
}
/// atan2(y, x): the angles of a box that avoids the origin and the branch cut (the negative x
/// axis) span those of its corners; otherwise [−π, π].
template <std::floating_point T>
inline Interval<T> atan2(const Interval<T>& y, const Interval<T>& x) {
  if (y.is_empty() || x.is_empty()) return Interval<T>::empty();
  const bool nan = y.maybe_nan || x.maybe_nan;
  const T pi = interval_detail::up(static_cast<T>(std::numbers::pi), interval_detail::libm_ulps);
  if (y.lo <= T(0) && y.hi >= T(0) && x.lo <= T(0)) return {-pi, pi, nan};
  const T c1 = std::atan2(y.lo, x.lo), c2 = std::atan2(y.lo, x.hi), c3 = std::atan2(y.hi, x.lo),
          c4 = std::atan2(y.hi, x.hi);
  return interval_detail::out(interval_detail::min4(c1, c2, c3, c4),
                              interval_detail::max4(c1, c2, c3, c4), nan,
                              interval_detail::libm_ulps);
}

}  // namespace zs
