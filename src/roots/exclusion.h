// roots/exclusion: cheap certificates the polynomial strategies check before their full
// isolation (a Sturm sequence costs O(n²) divisions and multiply-adds per ray): a polynomial
// whose Bernstein coefficients on [0, 1] all share a sign by a clear margin has no root there
// (convex-hull property, Farouki & Rajan 1987), and a sign change between the ends beyond their
// rounding bounds is a root (shadow rays need nothing more).
#pragma once

#include "roots/restrict.h"

namespace zs {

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

/// True only when P(0) and P(1) have opposite signs, each beyond its rounding bound: a root of
/// odd multiplicity lies in (0, 1).
bool certain_sign_change(const RayPolynomial& p);

}  // namespace zs
