// roots/polynomial: the exact polynomial family — sturm, descartes and closed-form. Each restricts
// a polynomial field to the ray with one Jet evaluation (roots/restrict) and isolates the first
// root of the univariate polynomial on [t0, t1] (docs/architecture.md §1).
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "roots/restrict.h"
#include "roots/root_finder.h"

namespace zs {

// Precision: these strategies compute the restriction, the Sturm sequence / Bernstein
// coefficients and the closed forms in double even when the object asks for float. Float
// coefficient pipelines lose and invent roots near tangency (measured before this project began:
// 38 hit/miss flips and wrong roots for a float Ferrari torus, none in double), and double costs no
// throughput there. The strategy says so in a creation warning.

/// Options shared by sturm and descartes.
struct PolynomialOptions {
  double tolerance = 1e-9;  ///< final bracket width in t
  int max_depth = 60;       ///< bisection levels (Sturm counts / Bernstein subdivision) per ray
};

// ---- building blocks, exposed for tests ----

/// A Sturm sequence p0 = P, p1 = P′, p_{k+1} = −rem(p_{k−1}, p_k), each scaled to max |coef| = 1.
/// Remainder coefficients below a relative threshold are zero, so a (near-)double root ends the
/// sequence at the (near-)gcd and is still counted once.
class SturmSequence {
 public:
  static constexpr int cap = RayPolynomial::max_degree + 1;
  explicit SturmSequence(const RayPolynomial& p);
  /// Sign changes of the sequence at s (zeros skipped).
  int variations(double s) const;
  /// Distinct real roots in (a, b].
  int count(double a, double b) const { return variations(a) - variations(b); }
  int size() const { return size_; }

 private:
  /// Member i has coefficients coef_[offset_[i] .. offset_[i] + degree_[i]]; the members are
  /// packed (degrees fall), so a quartic's sequence fills 15 doubles, not cap² — and nothing is
  /// zero-filled per ray.
  const double* member(int i) const { return coef_ + offset_[i]; }
  double* member(int i) { return coef_ + offset_[i]; }
  double coef_[cap * (cap + 1) / 2];
  int offset_[cap + 1];
  int degree_[cap];
  int size_ = 0;
};

/// Bernstein coefficients of P on [0, 1] (P.degree + 1 of them).
std::array<double, RayPolynomial::max_degree + 1> bernstein_coefficients(const RayPolynomial& p);
/// Sign variations of b[0..n] (zeros skipped): an upper bound on the roots in (0, 1), exact
/// when 0 or 1 (Descartes' rule in Bernstein form).
int sign_variations(const double* b, int n);

/// Real roots of c[0] + c[1]·s + … + c[n]·s^n, n ≤ 4, by closed forms (stable quadratic,
/// trigonometric/Cardano cubic, Ferrari quartic), each polished by `polish` Newton steps; in
/// no particular order. A discriminant within its rounding noise counts as zero, so a tangent
/// (double) root is returned rather than lost.
std::vector<double> closed_form_roots(const RayPolynomial& p, int polish);

/// Halvings of [0, 1] sturm's Bernstein isolation (certain_first_isolation) tries before the
/// Sturm sequence decides; roots/polynomial_wide runs the same search in lanes.
inline constexpr int sturm_isolation_depth = 6;

/// Where sturm's shadow rays (any root) look for a sign change inside (0, 1) before the
/// isolation: the dyadic points of [0, 1] to sixteenths, coarsest first. A shadow ray through
/// another part of its surface enters and leaves it, so P(0) and P(1) share a sign and the
/// certificate on the ends says nothing; P at one of these of the other sign than P(0), both
/// beyond their rounding bounds (RayPolynomial::error_bound), proves a root between at the cost
/// of a Horner evaluation, where the isolation's leaf with one certain variation took a median
/// 3 to 4 de Casteljau halvings (the 512² views of the degree 7–12 catalogue surfaces).
inline constexpr int interior_sample_count = 15;
inline constexpr std::array<double, interior_sample_count> interior_samples = [] {
  std::array<double, interior_sample_count> s{};
  int k = 0;
  for (int level = 1; level <= 4; ++level)
    for (int i = 1; i < 1 << level; i += 2) s[static_cast<size_t>(k++)] = static_cast<double>(i) / (1 << level);
  return s;
}();
/// The number of interior_samples tried (each counted as a step) and whether one proved a root
/// of P in (0, 1): the first whose value has the other sign than P(0), both beyond their error
/// bounds. None is tried when P(0) is within its own.
struct InteriorSignChange {
  int tried = 0;
  bool found = false;
};
InteriorSignChange interior_sign_change(const RayPolynomial& p);

/// How far past a hint hinted_first_root's certificate reaches, and the half-width of the
/// bracket it tries around the hint, as fractions of the span.
inline constexpr double hint_reach = 1.0 / 128;
inline constexpr double hint_half_width = 1.0 / 1024;

/// The first root of P when the neighbouring pixel's root (p.hint) proves where it is: P has
/// exactly one root in (0, b], b = hint + reach — the Bernstein coefficients of P(b·u) have one
/// sign variation by a clear margin (Descartes: exactly one root), and P(0), P(b) differ in sign
/// beyond their rounding — so the one of [0, h−w], [h−w, h+w], [h+w, b] that changes sign holds
/// it, and no Sturm sequence is needed; refined by Illinois to `tolerance` (in s). Empty when a
/// certificate fails: the full search decides. SturmFinder's first step for a hinted ray, and
/// the reference of roots/polynomial_wide, which takes it for eight rays at once.
std::optional<Root> hinted_first_root(const RayPolynomial& p, double tolerance, EvalStats& stats);

// ---- the strategies ----

/// Sturm sequence: counts distinct roots in (t0, t1], bisects on counts to isolate the first one,
/// then refines by Illinois on the polynomial. Double (tangent) roots are counted and found by
/// the count bisection. Certificates decide most rays before a sequence is built
/// (roots/exclusion: the root hint's, the [0, 1] Bernstein form's, its halving isolation's); a
/// ray that needs the sequence counts once in EvalStats::fallbacks.
class SturmFinder final : public RootFinder {
 public:
  explicit SturmFinder(const PolynomialOptions& options) : options_(options) {}
  std::optional<Root> first_root(const RayQuery& query, EvalStats& stats) const override;
  bool any_root(const RayQuery& query, EvalStats& stats) const override;
  /// The hinted rays of one degree take hinted_first_root together (roots/polynomial_wide);
  /// each other ray, and each the hint does not settle, goes on as first_root does.
  void first_roots_restricted(const RayQuery* const* queries, int count,
                              std::optional<Root>* roots, EvalStats* const* stats) const override;
  /// The first certificates of any_root for the rays of one degree together
  /// (roots/polynomial_wide); each ray they do not decide goes on as any_root does.
  void any_roots_restricted(const RayQuery* const* queries, int count, bool* any,
                            EvalStats* const* stats) const override;

 private:
  std::optional<Root> solve(const RayQuery& query, EvalStats& stats, bool any) const;
  /// solve's last step, for a ray every certificate left: the Sturm sequence's count
  /// bisection (counted in `fallbacks`) over [from, 1], `from` where the isolation's first leaf
  /// not certainly without a root starts (none before it).
  std::optional<Root> sequence_search(const RayPolynomial& p, EvalStats& stats, bool any,
                                      double from) const;
  PolynomialOptions options_;
};

/// Descartes' rule on Bernstein coefficients with de Casteljau subdivision, front half first.
/// A span with one critical point is decided exactly (Rolle): a sign change, a tangent root
/// (|P| ≤ error bound at the critical point) or nothing. A span still undecided at `tolerance`
/// is reported as a hit and counted in EvalStats::unresolved.
class DescartesFinder final : public RootFinder {
 public:
  explicit DescartesFinder(const PolynomialOptions& options) : options_(options) {}
  std::optional<Root> first_root(const RayQuery& query, EvalStats& stats) const override;
  bool any_root(const RayQuery& query, EvalStats& stats) const override;

 private:
  std::optional<Root> solve(const RayQuery& query, EvalStats& stats, bool any) const;
  PolynomialOptions options_;
};

/// Closed forms for degree ≤ 4 with Newton polishing (as POV-Ray does); the smallest root in
/// [t0, t1].
class ClosedFormFinder final : public RootFinder {
 public:
  explicit ClosedFormFinder(int polish) : polish_(polish) {}
  std::optional<Root> first_root(const RayQuery& query, EvalStats& stats) const override;
  bool any_root(const RayQuery& query, EvalStats& stats) const override;

 private:
  int polish_;
};

/// Registry entries for "sturm", "descartes" and "closed-form".
StrategyInfo sturm_strategy();
StrategyInfo descartes_strategy();
StrategyInfo closed_form_strategy();

}  // namespace zs
