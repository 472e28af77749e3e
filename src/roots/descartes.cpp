// The Descartes / Bernstein strategy: sign variations of Bernstein coefficients bound the roots
// in a span (exact for 0 and 1), de Casteljau halving refines the bound (Collins & Akritas 1976;
// Lane & Riesenfeld 1981), and Rolle's theorem decides spans with one critical point.
#include <algorithm>
#include <cmath>

#include "roots/exclusion.h"
#include "roots/polynomial.h"

namespace zs {
namespace {

constexpr int cap = RayPolynomial::max_degree + 1;
using Coefficients = std::array<double, cap>;

/// Splits b (on [lo, hi]) at the midpoint: `left` and `right` get the halves' coefficients
/// (roots/exclusion's kernels per degree).
void de_casteljau_half(const Coefficients& b, int n, Coefficients& left, Coefficients& right) {
  right = b;
  bernstein_halves(right.data(), left.data(), n);
}

/// P′ on [lo, hi] has Bernstein coefficients proportional to b[i+1] − b[i].
int derivative_variations(const Coefficients& b, int n) {
  Coefficients d{};
  for (int i = 0; i < n; ++i) d[static_cast<size_t>(i)] = b[static_cast<size_t>(i + 1)] - b[static_cast<size_t>(i)];
  return sign_variations(d.data(), n - 1);
}

struct Span {
  Coefficients b;
  double lo, hi;
};

/// P′ as a callable, for Illinois on the derivative.
struct Derivative {
  const RayPolynomial& p;
  double operator()(double s) const { return p.derivative(s); }
};

}  // namespace

std::array<double, RayPolynomial::max_degree + 1> bernstein_coefficients(const RayPolynomial& p) {
  // b_i = Σ_{j ≤ i} C(i, j)/C(n, j) · a_j (Farouki & Rajan 1987), by roots/exclusion's kernels.
  const BernsteinForm f = bernstein_form(p);
  Coefficients b{};
  std::copy(f.b.begin(), f.b.begin() + p.degree + 1, b.begin());
  return b;
}

int sign_variations(const double* b, int n) {
  int changes = 0;
  double last = 0;
  for (int i = 0; i <= n; ++i) {
    if (b[i] == 0) continue;
    if (last != 0 && (b[i] < 0) != (last < 0)) ++changes;
    last = b[i];
  }
  return changes;
}

std::optional<Root> DescartesFinder::solve(const RayQuery& q, EvalStats& stats, bool any) const {
  auto poly = restrict_to_ray(q, stats);
  if (!poly) return std::nullopt;
  const RayPolynomial& p = *poly;
  const int n = p.degree;
  if (p.c[0] == 0) return Root{p.t0, 0};
  if (n == 0) return std::nullopt;
  const double tol = options_.tolerance / p.span;
  auto root_in = [&](double a, double b, double pa, double pb) -> Root {
    ++stats.brackets;
    if (any) return Root{p.t_of(a), (b - a) * p.span};
    return p.root_of(refine_sign_change(p, a, b, pa, pb, tol, stats));
  };

  // Depth-first, front half first: `pending` holds the back halves still to look at.
  std::array<Span, 66> pending;
  int top = 0;
  Span cur{bernstein_coefficients(p), 0.0, 1.0};
  const double p_end = p(1.0);
  if (any && (p.c[0] < 0) != (p_end < 0)) return Root{p.t0, p.span};  // a sign change: a root
  for (int depth = 0;;) {
    const double lo = cur.lo, hi = cur.hi;
    const int v = sign_variations(cur.b.data(), n);
    bool done = v == 0;  // no root in (lo, hi)
    if (v == 0 && hi == 1.0 && p_end == 0) return Root{p.t_of(1.0), 0};
    if (v == 1) {
      const double pa = p(lo), pb = p(hi);
      if (pb == 0) return Root{p.t_of(hi), 0};
      if ((pa < 0) != (pb < 0)) return root_in(lo, hi, pa, pb);
      // The rounded Bernstein signs and Horner disagree: look closer.
    }
    if (v >= 1 && !done && derivative_variations(cur.b, n) == 1) {
      // One critical point c in the span (Rolle): at most two roots, decided by P(c).
      const double da = p.derivative(lo), db = p.derivative(hi);
      if (da != 0 && db != 0 && (da < 0) != (db < 0)) {
        const Bracket<double> critical =
            refine_sign_change(Derivative{p}, lo, hi, da, db, tol, stats);
        const double c0 = critical.a, c1 = critical.b;
        const double c = 0.5 * (c0 + c1);
        const double pa = p(lo), pc = p(c), pb = p(hi);
        if (pc != 0 && (pc < 0) != (pa < 0)) return root_in(lo, c, pa, pc);
        if (std::abs(pc) <= p.error_bound(c)) {
          ++stats.brackets;  // a tangent root, to the evaluation's rounding
          return Root{p.t_of(c0), (c1 - c0) * p.span};
        }
        if ((pb < 0) != (pc < 0) || pb == 0) {
          if (pb == 0) return Root{p.t_of(hi), 0};
          return root_in(c, hi, pc, pb);
        }
        done = true;  // P keeps its sign on [lo, c] and on [c, hi]: a near miss
      }
    }
    if (!done) {
      if (hi - lo <= tol || depth >= options_.max_depth || top >= static_cast<int>(pending.size())) {
        // Still two or more sign variations at the tolerance: a tangent contact or a near miss
        // closer than the tolerance. Reported as a hit, and counted.
        ++stats.unresolved;
        if (hi - lo > tol) ++stats.budget_exhausted;
        return Root{p.t_of(lo), (hi - lo) * p.span};
      }
      Span left{}, right{};
      de_casteljau_half(cur.b, n, left.b, right.b);
      const double mid = 0.5 * (lo + hi);
      left.lo = lo, left.hi = mid;
      right.lo = mid, right.hi = hi;
      ++stats.steps;
      pending[static_cast<size_t>(top++)] = right;
      cur = left;
      ++depth;
      continue;
    }
    if (top == 0) return std::nullopt;
    cur = pending[static_cast<size_t>(--top)];
    // Depth of a popped span: its width tells it.
    depth = static_cast<int>(std::lround(-std::log2(cur.hi - cur.lo)));
  }
}

std::optional<Root> DescartesFinder::first_root(const RayQuery& q, EvalStats& stats) const {
  return solve(q, stats, false);
}

bool DescartesFinder::any_root(const RayQuery& q, EvalStats& stats) const {
  return solve(q, stats, true).has_value();
}

}  // namespace zs
