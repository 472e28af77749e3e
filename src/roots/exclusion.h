// roots/exclusion: cheap certificates the polynomial strategies check before their full
// isolation (a Sturm sequence costs O(n²) divisions and multiply-adds per ray): a polynomial
// whose Bernstein coefficients on [0, 1] all share a sign by a clear margin has no root there
// (convex-hull property, Farouki & Rajan 1987), and a sign change between the ends beyond their
// rounding bounds is a root (shadow rays need nothing more).
#pragma once

#include <array>

#include "roots/restrict.h"

namespace zs {

/// P's Bernstein coefficients on [0, 1], b_i = Σ_{j ≤ i} C(i, j)/C(n, j)·c_j (Farouki & Rajan
/// 1987), and their largest magnitude: computed once per ray and shared by the certificates
/// below. Degrees 2…16 by unrolled loops per degree (roots/fixed_degree), the generic loop's sums
/// in its order.
struct BernsteinForm {
  std::array<double, RayPolynomial::max_degree + 1> b;  ///< b[0..degree]
  double largest = 0;                                    ///< max |b_i|
  int degree = 0;
};
BernsteinForm bernstein_form(const RayPolynomial& p);
/// Row i of bernstein_form's weights for degree n: w[j] = C(i, j)/C(n, j), j ≤ i, for kernels
/// that convert several polynomials at once (roots/polynomial_wide) with the same products.
const double* bernstein_weights(int n, int i);

/// True only when P certainly has no root on [0, 1]: every Bernstein coefficient has the sign
/// of the others and exceeds `margin`·max|b| (b_0 = P(0), exact: nonzero) — a margin far above rounding (~n·ε·Σ|c|) and
/// above the Sturm remainder threshold that merges close roots into a tangent one, so a ray it
/// excludes is one the Sturm count would also find empty. False means "not decided".
bool certainly_no_root(const RayPolynomial& p, double margin = 1e-6);

/// The sign variations of P's Bernstein coefficients on [0, 1] when every coefficient exceeds
/// `margin`·max|b| in magnitude (so rounding cannot flip a sign) — b_0 = P(0) = c_0, exact,
/// needs only to be nonzero — else −1. 0 means no root in
/// [0, 1]; 1 means exactly one root in (0, 1), a simple one (Descartes' rule in Bernstein form
/// is exact for 0 and 1).
int certain_bernstein_variations(const RayPolynomial& p, double margin = 1e-6);
/// The same, from P's Bernstein form.
int certain_variations(const BernsteinForm& f, double margin = 1e-6);

/// Where a de Casteljau halving search of P's Bernstein coefficients on [0, 1] puts P's first
/// root. Each dyadic leaf [lo, hi] is judged like certain_bernstein_variations — every
/// coefficient beyond `margin`·max|b| of the whole interval's (rounding of the conversion and
/// of ≤ max_depth halvings, each a convex combination, stays far below that), except b_0 on a
/// leaf starting at 0, which is P(0) itself and needs only to be nonzero: 0 variations, no root
/// there; 1, exactly one root, simple, in (lo, hi). Leaves are visited in ray order, so
/// `one` means every earlier leaf certainly has none: [lo, hi] holds the first root.
/// `undecided` when a leaf within max_depth halvings could not be judged (a near-tangent, a
/// root cluster, a coefficient too close to 0): the caller's full search decides.
struct BernsteinIsolation {
  enum class Kind { none, one, undecided };
  Kind kind = Kind::undecided;
  double lo = 0, hi = 1;  ///< the leaf holding the first root, for Kind::one
  int halvings = 0;       ///< de Casteljau halvings done (a strategy's "steps")
};
BernsteinIsolation certain_first_isolation(const RayPolynomial& p, int max_depth,
                                           double margin = 1e-6);
BernsteinIsolation certain_first_isolation(const BernsteinForm& f, int max_depth,
                                           double margin = 1e-6);

/// De Casteljau's halving of f at 1/2: the Bernstein forms of P on [0, ½] and [½, 1], each as
/// a polynomial in its own [0, 1] (largest: f's, the bound the isolation judges leaves by).
void bernstein_halves(const BernsteinForm& f, BernsteinForm& left, BernsteinForm& right);
/// The same on coefficients b[0..n], n ≤ RayPolynomial::max_degree: left[0..n] gets the left
/// half's, b the right half's (the Descartes strategy's halvings).
void bernstein_halves(double* b, double* left, int n);

/// The generic loops over a run-time degree, which the kernels per degree above reproduce bit
/// for bit (tests/roots/isolation_test).
namespace generic_kernels {
BernsteinForm bernstein_form(const RayPolynomial& p);
void bernstein_halves(const BernsteinForm& f, BernsteinForm& left, BernsteinForm& right);
BernsteinIsolation certain_first_isolation(const BernsteinForm& f, int max_depth,
                                           double margin = 1e-6);
}  // namespace generic_kernels

/// True only when P(0) and P(1) have opposite signs, each beyond its rounding bound: a root of
/// odd multiplicity lies in (0, 1).
bool certain_sign_change(const RayPolynomial& p);

}  // namespace zs
