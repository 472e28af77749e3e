// roots/exclusion: cheap certificates the polynomial strategies check before their full
// isolation (a Sturm sequence costs O(n²) divisions and multiply-adds per ray): a polynomial
// whose Bernstein coefficients on [0, 1] all share a sign by a clear margin has no root there
// (convex-hull property, Farouki & Rajan 1987), and a sign change between the ends beyond their
// rounding bounds is a root (shadow rays need nothing more).
#pragma once

#include <array>
#include <limits>

#include "roots/restrict.h"

namespace zs {

/// The most halvings certain_first_isolation does (deeper max_depth is clamped to it).
inline constexpr int isolation_max_depth = 16;

/// How far rounding can move a computed Bernstein coefficient of a degree-n polynomial whose
/// coefficients' magnitudes sum to `sum` (Σ|c_k|), in the certificates below: every |b_i| must
/// exceed it for its sign to count. A rigorous bound γ_m·sum + DBL_MIN (γ_m = m·u/(1 − m·u),
/// Higham §3.1) with m = 20n + 4, the sum of
/// - the conversion, b_i = Σ_{j ≤ i} fl(C(i, j)/C(n, j))·c_j: i + 2 roundings of terms whose
///   magnitudes sum to ≤ Σ|c_j| (each weight ≤ 1), γ_{n+2};
/// - de Casteljau's halvings, up to isolation_max_depth (16) levels: each of a halving's n levels
///   rounds values that are convex combinations of the form's, |b| ≤ Σ|c_j|, and passes the
///   error it was given on unchanged in size, 16n·u;
/// - the coefficients' own rounding as RayPolynomial::error_bound allows for it, γ_{2n+1}, and
///   the hint's scaling c_k·b^k (k + 1 roundings), γ_{n+1}.
/// So a certain sign is the sign of the exact Bernstein coefficient of the polynomial the
/// coefficients describe. At degree 12 that is 2.7e-14·Σ|c_k|; the sum, not max|b_i|, is the
/// scale because near-cancelling monomial coefficients round at their own size (on the
/// high-degree catalogue surfaces' rays Σ|c_k| is a median 10⁴ times max|b_i|). The coherent
/// and pencil fits' coefficients differ from a Jet's by more (Σ|δc_k| on the 512² sarti view's
/// rays that reached a Sturm sequence before: a median 1.4e-14·Σ|c_k|, at most 3.5e-11;
/// tests/roots/pencil_test holds each to 2e-11): that is the restriction's error, which the
/// Sturm sequence searching the same coefficients does not allow for either, and a verdict it
/// could turn is a near-tangent.
inline double bernstein_clearance(double factor, double sum) {
  return factor * sum + std::numeric_limits<double>::min();
}
/// γ_m for `degree` ≤ RayPolynomial::max_degree: bernstein_clearance(bernstein_clearance_factor(n),
/// Σ|c_k|). A table made at compile time: every conversion reads it.
inline constexpr auto bernstein_clearance_factors = [] {
  std::array<double, RayPolynomial::max_degree + 1> gamma{};
  constexpr double u = std::numeric_limits<double>::epsilon() / 2;
  for (int degree = 0; degree <= RayPolynomial::max_degree; ++degree) {
    const double n = degree;
    // conversion, halvings, the coefficients' rounding, the hint's scaling (above)
    const double m = (n + 2) + isolation_max_depth * n + (2 * n + 1) + (n + 1);
    gamma[static_cast<size_t>(degree)] = m * u / (1 - m * u);
  }
  return gamma;
}();
inline double bernstein_clearance_factor(int degree) {
  return bernstein_clearance_factors[static_cast<size_t>(degree)];
}

/// P's Bernstein coefficients on [0, 1], b_i = Σ_{j ≤ i} C(i, j)/C(n, j)·c_j (Farouki & Rajan
/// 1987), and the clearance their signs are judged by: computed once
/// per ray and shared by the certificates below. Degrees 2…16 by unrolled loops per degree
/// (roots/fixed_degree), the generic loop's sums in its order.
struct BernsteinForm {
  std::array<double, RayPolynomial::max_degree + 1> b;  ///< b[0..degree]
  double clear = 0;  ///< the clearance of Σ|c_k| at `degree`, also for the halves
  int degree = 0;
};
BernsteinForm bernstein_form(const RayPolynomial& p);
/// Row i of bernstein_form's weights for degree n: w[j] = C(i, j)/C(n, j), j ≤ i, for kernels
/// that convert several polynomials at once (roots/polynomial_wide) with the same products.
const double* bernstein_weights(int n, int i);

/// True only when P certainly has no root on [0, 1]: every Bernstein coefficient has the sign
/// of the others and exceeds the clearance (b_0 = P(0), exact: nonzero), so P itself keeps that
/// sign by more than its rounding. False means "not decided". Tangent rays: a ray that touches
/// the surface (a double root of the computed P, within its rounding) is never excluded; one
/// that passes closer than the Sturm sequence's merging of a near pair (remainder_threshold,
/// sturm.cpp) but clear of rounding is excluded, where the sequence would have called it a
/// tangent hit. Either is a near-tangent (the long-double reference marks a miss within half a
/// pixel of the surface as grazing, and `compare` counts those apart); the certificate's
/// answer is the one true of the coefficients.
bool certainly_no_root(const RayPolynomial& p);

/// The sign variations of P's Bernstein coefficients on [0, 1] when every coefficient exceeds
/// the clearance in magnitude (so rounding cannot flip a sign) — b_0 = P(0) = c_0, exact,
/// needs only to be nonzero — else −1. 0 means no root in
/// [0, 1]; 1 means exactly one root in (0, 1), a simple one (Descartes' rule in Bernstein form
/// is exact for 0 and 1).
int certain_bernstein_variations(const RayPolynomial& p);
/// The same, from P's Bernstein form.
int certain_variations(const BernsteinForm& f);

/// Where a de Casteljau halving search of P's Bernstein coefficients on [0, 1] puts P's first
/// root. Each dyadic leaf [lo, hi] is judged like certain_bernstein_variations — every
/// coefficient beyond the whole interval's clearance (which covers its halvings), except b_0
/// on a leaf starting at 0, which is P(0) itself and needs only to be nonzero: 0 variations, no root
/// there; 1, exactly one root, simple, in (lo, hi). Leaves are visited in ray order, so
/// `one` means every earlier leaf certainly has none: [lo, hi] holds the first root.
/// `undecided` when a leaf within max_depth halvings could not be judged (a near-tangent, a
/// root cluster, a coefficient too close to 0): [lo, hi] is that leaf, the first in ray order
/// not judged, so P certainly has no root before lo; the caller's full search decides from
/// there.
struct BernsteinIsolation {
  enum class Kind { none, one, undecided };
  Kind kind = Kind::undecided;
  double lo = 0, hi = 1;  ///< the leaf holding the first root (Kind::one) or the first undecided one
  int halvings = 0;       ///< de Casteljau halvings done (a strategy's "steps")
};
BernsteinIsolation certain_first_isolation(const RayPolynomial& p, int max_depth);
BernsteinIsolation certain_first_isolation(const BernsteinForm& f, int max_depth);

/// De Casteljau's halving of f at 1/2: the Bernstein forms of P on [0, ½] and [½, 1], each as
/// a polynomial in its own [0, 1] (clear: f's, the bound the isolation judges leaves by).
void bernstein_halves(const BernsteinForm& f, BernsteinForm& left, BernsteinForm& right);
/// The same on coefficients b[0..n], n ≤ RayPolynomial::max_degree: left[0..n] gets the left
/// half's, b the right half's (the Descartes strategy's halvings).
void bernstein_halves(double* b, double* left, int n);

/// The generic loops over a run-time degree, which the kernels per degree above reproduce bit
/// for bit (tests/roots/isolation_test).
namespace generic_kernels {
BernsteinForm bernstein_form(const RayPolynomial& p);
void bernstein_halves(const BernsteinForm& f, BernsteinForm& left, BernsteinForm& right);
BernsteinIsolation certain_first_isolation(const BernsteinForm& f, int max_depth);
}  // namespace generic_kernels

/// True only when P(0) and P(1) have opposite signs, each beyond its rounding bound: a root of
/// odd multiplicity lies in (0, 1).
bool certain_sign_change(const RayPolynomial& p);

}  // namespace zs
