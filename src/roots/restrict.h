// roots/restrict: the polynomial strategies' common ground — the restriction of a polynomial field
// to a ray as a univariate polynomial (by jets), its evaluation with an error bound, and the
// adapter to the shared bracket refiner of roots/refine (docs/architecture.md §1, §5).
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "roots/refine.h"
#include "roots/root_finder.h"

namespace zs {

/// P(s) = g(t0 + s·(t1 − t0)) = Σ c_k s^k for s in [0, 1]. The ray is rescaled so that the unit
/// interval is the span: Bernstein conversion is then the textbook formula and one tolerance in
/// s serves every span length.
struct RayPolynomial {
  static constexpr int max_degree = 16;   ///< the largest Jet the tape is instantiated for
  std::array<double, max_degree + 1> c{};  ///< c[0..degree]; higher entries are 0
  int degree = 0;                          ///< after trimming negligible leading terms
  double t0 = 0, span = 0;                 ///< t = t0 + s·span
  /// Where the first root likely is, in s (the neighbouring pixel's root, from a coherent
  /// source); NaN when unknown. Only a starting point: a strategy that uses it still proves
  /// the root it returns is the first (see SturmFinder).
  double hint = std::numeric_limits<double>::quiet_NaN();

  double t_of(double s) const { return t0 + s * span; }
  /// P(s) by Horner's rule.
  double operator()(double s) const {
    double r = c[static_cast<size_t>(degree)];
    for (int k = degree - 1; k >= 0; --k) r = r * s + c[static_cast<size_t>(k)];
    return r;
  }
  /// A bound on |P(s) − computed P(s)|: Horner's γ_2n·Σ|c_k||s|^k (Higham, Accuracy and
  /// Stability, §5.1) plus the same again for the rounding already in the coefficients, which
  /// the jet evaluation computes with a comparable number of operations per term.
  double error_bound(double s) const;
  /// P′(s).
  double derivative(double s) const;
  /// A bracket in s reported as a root in t, as roots/refine's to_root does.
  Root root_of(const Bracket<double>& br) const {
    const Root r = to_root(br);
    return Root{t_of(r.t), r.t_err * span};
  }
};

/// The smallest Jet size the tape can be evaluated with, for `degree`; 0 when none is large
/// enough (degree > RayPolynomial::max_degree) or the field is not a polynomial.
int jet_size_for_degree(int degree);

/// Restricts the polynomial field of `query` to [t0, t1] with one Jet evaluation (counted in
/// stats.evals). Empty when the field is not a polynomial, its degree exceeds max_degree, the
/// span is empty, or a coefficient is not finite (counted in stats.nonfinite).
/// When query.polynomial is set (a coherent restriction computed it), returns that instead
/// (counted in stats.coherent, not in evals).
std::optional<RayPolynomial> restrict_to_ray(const RayQuery& query, EvalStats& stats);

/// The coefficients c[0..degree] of f(origin + s·direction) in s, by one Jet evaluation (not
/// counted); false when the field is not a polynomial of degree ≤ max_degree or a coefficient is
/// not finite. The building block of restrict_to_ray and of the coherent restriction.
bool jet_coefficients(const expr::Tape& field, const glm::dvec3& origin,
                      const glm::dvec3& direction, double* c);

/// Drops leading coefficients of `p` (c[0..degree] set, higher ones anything) that cannot change
/// P by more than its rounding on [0, 1], and zeroes the rest: what restrict_to_ray does to its
/// jet coefficients, shared with other ways of computing them.
void trim_restriction(RayPolynomial& p, int degree);

/// Evaluations one refinement of a sign change may take (polynomial and interval strategies):
/// ample for Illinois to reach any tolerance — bisection from [0, 1] gets to one ulp in about 53
/// steps. Used up, the bracket so far is the root and the ray counts in budget_exhausted.
inline constexpr long sign_change_refine_budget = 200;

/// Refines a sign change of g on [a, b] (g(a), g(b) finite with opposite signs, or one of them 0)
/// with the shared Illinois refiner of roots/refine.h to width `tolerance`, counting each
/// evaluation in stats.refine_iterations. G is anything with `double operator()(double)` that is
/// finite on [a, b] — a RayPolynomial (Horner) or its derivative. Returns the final bracket, its
/// `a` the end nearest the original a. (The refiner gives up only on a NaN boundary, which a
/// polynomial with finite coefficients does not have; the given bracket, a proven sign change,
/// would stand then.)
template <class G>
Bracket<double> refine_sign_change(const G& g, double a, double b, double ga, double gb,
                                   double tolerance, EvalStats& stats) {
  const Bracket<double> br{a, b, ga, gb};
  return illinois(g, br, RefineOptions{tolerance, sign_change_refine_budget}, stats).value_or(br);
}

}  // namespace zs
