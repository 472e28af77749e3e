// math/jet: truncated Taylor series in one variable. A tape evaluated on Jet<T,N> inputs
// x = o + s·d gives the coefficients of g(s) = f(o + s·d) exactly when f is a polynomial of degree
// ≤ N — the restriction the polynomial root finders start from (docs/architecture.md §1).
#pragma once

#include <array>
#include <cmath>
#include <concepts>
#include <limits>
#include <ostream>
#include <type_traits>

#include "math/dual.h"

namespace zs {

/// c[0] + c[1]·s + … + c[N]·s^N, all products truncated after s^N.
///
/// Only polynomial operations are series operations: + − × ÷ (by any jet with c[0] ≠ 0, the
/// series quotient) and integer powers. Every other function (sqrt, sin, min, …) is applied to a
/// constant jet as to a number and gives NaN coefficients for a non-constant one: the polynomial
/// strategies run only on tapes the compiler proved polynomial, where those ops never see a
/// variable (docs/architecture.md §1; StrategyInfo::polynomial_only rejects the rest before
/// rendering).
template <class T, int N>
struct Jet {
  static_assert(N >= 1, "a Jet needs at least the linear term");
  std::array<T, N + 1> c;  ///< Taylor coefficients, c[k] multiplies s^k

  /// Uninitialised, like a built-in number, so scratch arrays cost nothing; `Jet{}` is all zeros.
  Jet() = default;
  /// A constant.
  constexpr Jet(T k) : c{} { c[0] = k; }  // NOLINT: implicit on purpose, constants mix freely
  /// value + slope·s: a coordinate along the ray.
  static constexpr Jet line(T value, T slope) {
    Jet r(value);
    r.c[1] = slope;
    return r;
  }
  static constexpr Jet nan() {
    Jet r;
    r.c.fill(std::numeric_limits<T>::quiet_NaN());
    return r;
  }
  /// True when every coefficient but c[0] is zero.
  constexpr bool is_constant() const {
    for (int k = 1; k <= N; ++k)
      if (c[k] != T(0)) return false;
    return true;
  }

  constexpr Jet operator+() const { return *this; }
  constexpr Jet operator-() const {
    Jet r;
    for (int k = 0; k <= N; ++k) r.c[k] = -c[k];
    return r;
  }
  constexpr Jet& operator+=(const Jet& b) {
    for (int k = 0; k <= N; ++k) c[k] += b.c[k];
    return *this;
  }
  constexpr Jet& operator-=(const Jet& b) {
    for (int k = 0; k <= N; ++k) c[k] -= b.c[k];
    return *this;
  }
  constexpr Jet& operator*=(T b) {
    for (int k = 0; k <= N; ++k) c[k] *= b;
    return *this;
  }
  constexpr Jet& operator/=(T b) {
    for (int k = 0; k <= N; ++k) c[k] /= b;
    return *this;
  }

  friend constexpr Jet operator+(Jet a, const Jet& b) { return a += b; }
  friend constexpr Jet operator-(Jet a, const Jet& b) { return a -= b; }
  /// The Cauchy product truncated at s^N: O(N²). The same object twice is a square, which needs
  /// half the products.
  friend constexpr Jet operator*(const Jet& a, const Jet& b) {
    Jet r;
    if (&a == &b) {
      for (int k = 0; k <= N; ++k) {
        T s = T(0);
        for (int i = 0; 2 * i < k; ++i) s += a.c[i] * a.c[k - i];
        s += s;
        if (k % 2 == 0) s += a.c[k / 2] * a.c[k / 2];
        r.c[k] = s;
      }
      return r;
    }
    for (int k = 0; k <= N; ++k) {
      T s = T(0);
      for (int i = 0; i <= k; ++i) s += a.c[i] * b.c[k - i];
      r.c[k] = s;
    }
    return r;
  }
  /// The series quotient: q = a/b ⇔ a = q·b, solved term by term (b.c[0] ≠ 0, else NaN/inf).
  friend constexpr Jet operator/(const Jet& a, const Jet& b) {
    Jet q;
    const T inv = T(1) / b.c[0];
    for (int k = 0; k <= N; ++k) {
      T s = a.c[k];
      for (int j = 1; j <= k; ++j) s -= b.c[j] * q.c[k - j];
      q.c[k] = s * inv;
    }
    return q;
  }
  friend constexpr Jet operator*(Jet a, T b) { return a *= b; }
  friend constexpr Jet operator*(T a, Jet b) { return b *= a; }
  friend constexpr Jet operator/(Jet a, T b) { return a /= b; }

  friend std::ostream& operator<<(std::ostream& os, const Jet& x) {
    os << '(';
    for (int k = 0; k <= N; ++k) os << (k ? ", " : "") << x.c[k];
    return os << ')';
  }
};

template <class T, int N>
struct scalar_of<Jet<T, N>> {
  using type = T;
};
template <class T, int N>
constexpr T value_of(const Jet<T, N>& x) {
  return x.c[0];
}

namespace jet_detail {
/// f applied to a constant jet; NaN coefficients for a varying one (not a series operation here).
template <class T, int N, class F>
inline Jet<T, N> lift(const Jet<T, N>& a, F f) {
  return a.is_constant() ? Jet<T, N>(f(a.c[0])) : Jet<T, N>::nan();
}
template <class T, int N, class F>
inline Jet<T, N> lift2(const Jet<T, N>& a, const Jet<T, N>& b, F f) {
  return a.is_constant() && b.is_constant() ? Jet<T, N>(f(a.c[0], b.c[0])) : Jet<T, N>::nan();
}
}  // namespace jet_detail

/// x^n by the squaring chain of zs::ipow (each squaring a half-cost square); n < 0 divides.
template <class T, int N>
constexpr Jet<T, N> ipow(Jet<T, N> x, int n) {
  if (n == 0) return Jet<T, N>(T(1));
  unsigned m = n < 0 ? 0u - static_cast<unsigned>(n) : static_cast<unsigned>(n);
  while ((m & 1u) == 0u) {
    x = x * x;
    m >>= 1;
  }
  Jet<T, N> r = x;
  m >>= 1;
  while (m != 0u) {
    x = x * x;
    if (m & 1u) r = r * x;
    m >>= 1;
  }
  return n < 0 ? Jet<T, N>(T(1)) / r : r;
}

// Non-polynomial functions: numbers for constant jets, NaN otherwise (see Jet).
template <class T, int N>
inline Jet<T, N> sqrt(const Jet<T, N>& a) {
  return jet_detail::lift(a, [](T v) { return std::sqrt(v); });
}
template <class T, int N>
inline Jet<T, N> abs(const Jet<T, N>& a) {
  return jet_detail::lift(a, [](T v) { return std::abs(v); });
}
template <class T, int N>
inline Jet<T, N> sign(const Jet<T, N>& a) {
  return jet_detail::lift(a, [](T v) { return zs::sign(v); });
}
template <class T, int N>
inline Jet<T, N> floor(const Jet<T, N>& a) {
  return jet_detail::lift(a, [](T v) { return std::floor(v); });
}
template <class T, int N>
inline Jet<T, N> sin(const Jet<T, N>& a) {
  return jet_detail::lift(a, [](T v) { return std::sin(v); });
}
template <class T, int N>
inline Jet<T, N> cos(const Jet<T, N>& a) {
  return jet_detail::lift(a, [](T v) { return std::cos(v); });
}
template <class T, int N>
inline Jet<T, N> tan(const Jet<T, N>& a) {
  return jet_detail::lift(a, [](T v) { return std::tan(v); });
}
template <class T, int N>
inline Jet<T, N> asin(const Jet<T, N>& a) {
  return jet_detail::lift(a, [](T v) { return std::asin(v); });
}
template <class T, int N>
inline Jet<T, N> acos(const Jet<T, N>& a) {
  return jet_detail::lift(a, [](T v) { return std::acos(v); });
}
template <class T, int N>
inline Jet<T, N> atan(const Jet<T, N>& a) {
  return jet_detail::lift(a, [](T v) { return std::atan(v); });
}
template <class T, int N>
inline Jet<T, N> exp(const Jet<T, N>& a) {
  return jet_detail::lift(a, [](T v) { return std::exp(v); });
}
template <class T, int N>
inline Jet<T, N> log(const Jet<T, N>& a) {
  return jet_detail::lift(a, [](T v) { return std::log(v); });
}
template <class T, int N>
inline Jet<T, N> min(const Jet<T, N>& a, const Jet<T, N>& b) {
  return jet_detail::lift2(a, b, [](T u, T v) { return zs::min(u, v); });
}
template <class T, int N>
inline Jet<T, N> max(const Jet<T, N>& a, const Jet<T, N>& b) {
  return jet_detail::lift2(a, b, [](T u, T v) { return zs::max(u, v); });
}
template <class T, int N>
inline Jet<T, N> mod(const Jet<T, N>& a, const Jet<T, N>& b) {
  return jet_detail::lift2(a, b, [](T u, T v) { return zs::mod(u, v); });
}
template <class T, int N>
inline Jet<T, N> atan2(const Jet<T, N>& a, const Jet<T, N>& b) {
  return jet_detail::lift2(a, b, [](T u, T v) { return std::atan2(u, v); });
}
/// a^b: a series only for a constant whole exponent 0 ≤ b ≤ 64 (what POW_INT folding leaves
/// behind in unfolded tapes); a number for constant jets; NaN otherwise.
template <class T, int N>
inline Jet<T, N> pow(const Jet<T, N>& a, const Jet<T, N>& b) {
  if (b.is_constant() && std::floor(b.c[0]) == b.c[0] && b.c[0] >= T(0) && b.c[0] <= T(64))
    return ipow(a, static_cast<int>(b.c[0]));
  return jet_detail::lift2(a, b, [](T u, T v) { return std::pow(u, v); });
}

}  // namespace zs
