// The Sturm-sequence strategy (Sturm 1829; POV-Ray's `sturm` solver is the renderer precedent):
// distinct-root counts by sign variations, bisection on counts, Illinois refinement.
#include <algorithm>
#include <cmath>
#include <limits>

#include "roots/exclusion.h"
#include "roots/polynomial.h"
#include "roots/polynomial_wide.h"

namespace zs {
namespace {

/// Remainder coefficients at or below this fraction of the magnitudes that cancelled in the
/// division are taken as zero. Rounding leaves ~1e-15 of them; a genuine remainder of a root pair
/// δ apart is ~δ², so pairs closer than ~1e-5 of the span merge into one (tangent) root.
constexpr double remainder_threshold = 1e-10;

double horner(const double* c, int n, double s) {
  double r = c[n];
  for (int k = n - 1; k >= 0; --k) r = r * s + c[k];
  return r;
}

/// Scales c[0..n] to max |c| = 1; returns false when all are zero.
bool normalise(double* c, int n) {
  double m = 0;
  for (int k = 0; k <= n; ++k) m = std::max(m, std::abs(c[k]));
  if (!(m > 0)) return false;
  const double inv = 1 / m;
  for (int k = 0; k <= n; ++k) c[k] *= inv;
  return true;
}

/// Whether P(s) is zero to within what the restriction's rounding could leave of a double root:
/// |P(s)| ≤ 1e-8·Σ|c_k|·s^k. A pair of roots closer than ~1e-5 of the span (which the sequence
/// merges, see remainder_threshold) passes; a count that rounding invented, at a clear minimum
/// of P, does not.
bool nearly_vanishes(const RayPolynomial& p, double s) {
  double magnitude = 0;
  for (int k = p.degree; k >= 0; --k) magnitude = magnitude * s + std::abs(p.c[static_cast<size_t>(k)]);
  return std::abs(p(s)) <= 1e-8 * magnitude;
}

}  // namespace

std::optional<Root> hinted_first_root(const RayPolynomial& p, double tolerance, EvalStats& stats) {
  const double h = p.hint;
  if (!(h > 0 && h < 1)) return std::nullopt;  // also NaN: no hint
  const double b = std::min(1.0, h + hint_reach);
  RayPolynomial scaled = p;  // P(b·u), u ∈ [0, 1]
  double power = 1;
  for (int k = 1; k <= p.degree; ++k) {
    power *= b;
    scaled.c[static_cast<size_t>(k)] *= power;
  }
  if (certain_bernstein_variations(scaled) != 1) return std::nullopt;
  const double p0 = p.c[0], pb = p(b);
  if ((p0 < 0) == (pb < 0) || !(std::abs(p0) > p.error_bound(0.0)) ||
      !(std::abs(pb) > p.error_bound(b)))
    return std::nullopt;
  // The single root lies past s where P(s) has left P(0)'s sign (or vanishes).
  const auto past_root = [negative = p0 < 0](double v) { return v == 0 || (v < 0) != negative; };
  double lo = 0, p_lo = p0, hi = b, p_hi = pb;
  const double left = h - hint_half_width, right = h + hint_half_width;
  if (left > 0) {
    const double v = p(left);
    if (past_root(v)) hi = left, p_hi = v;
    else lo = left, p_lo = v;
  }
  if (hi == b && right < b) {
    const double v = p(right);
    if (past_root(v)) hi = right, p_hi = v;
    else lo = right, p_lo = v;
  }
  ++stats.brackets;
  if (p_hi == 0) return Root{p.t_of(hi), 0};
  return p.root_of(refine_sign_change(p, lo, hi, p_lo, p_hi, tolerance, stats));
}

InteriorSignChange interior_sign_change(const RayPolynomial& p) {
  InteriorSignChange result;
  const double p0 = p.c[0];
  if (!(std::abs(p0) > p.error_bound(0.0))) return result;
  for (const double s : interior_samples) {
    ++result.tried;
    const double v = p(s);
    if ((v < 0) != (p0 < 0) && std::abs(v) > p.error_bound(s)) {
      result.found = true;
      break;
    }
  }
  return result;
}

SturmSequence::SturmSequence(const RayPolynomial& poly) {
  const int n = poly.degree;
  double* p0 = coef_;
  for (int k = 0; k <= n; ++k) p0[k] = poly.c[static_cast<size_t>(k)];
  offset_[0] = 0;
  degree_[0] = n;
  offset_[1] = n + 1;
  size_ = 1;
  if (!normalise(p0, n) || n == 0) return;
  double* p1 = member(1);
  for (int k = 1; k <= n; ++k) p1[k - 1] = k * p0[k];
  degree_[1] = n - 1;
  offset_[2] = offset_[1] + n;
  normalise(p1, n - 1);
  size_ = 2;
  double r[cap];
  while (size_ < cap && degree_[size_ - 1] > 0) {
    const double* u = member(size_ - 2);
    const double* v = member(size_ - 1);
    const int du = degree_[size_ - 2], dv = degree_[size_ - 1];
    for (int k = 0; k <= du; ++k) r[k] = u[k];
    double magnitude = 1;  // u is normalised
    for (int i = du; i >= dv; --i) {
      const double q = r[i] / v[dv];
      magnitude = std::max(magnitude, std::abs(q));  // |q|·max|v| with max|v| = 1
      for (int j = 0; j <= dv; ++j) r[i - dv + j] -= q * v[j];
      r[i] = 0;
    }
    int dr = dv - 1;
    while (dr >= 0 && std::abs(r[dr]) <= remainder_threshold * magnitude) --dr;
    if (dr < 0) break;  // u and v share a factor: the sequence ends at their gcd
    double* next = member(size_);
    for (int k = 0; k <= dr; ++k) next[k] = -r[k];
    normalise(next, dr);
    degree_[size_] = dr;
    offset_[size_ + 1] = offset_[size_] + dr + 1;
    ++size_;
  }
}

int SturmSequence::variations(double s) const {
  int changes = 0;
  double last = 0;
  for (int i = 0; i < size_; ++i) {
    const double v = horner(member(i), degree_[i], s);
    if (v == 0) continue;
    if (last != 0 && (v < 0) != (last < 0)) ++changes;
    last = v;
  }
  return changes;
}

std::optional<Root> SturmFinder::solve(const RayQuery& q, EvalStats& stats, bool any) const {
  auto poly = restrict_to_ray(q, stats);
  if (!poly) return std::nullopt;
  const RayPolynomial& p = *poly;
  if (p.c[0] == 0) return Root{p.t0, 0};  // exactly on the surface at t0
  if (p.degree == 0) return std::nullopt;
  if (!any) {
    if (auto root = hinted_first_root(p, options_.tolerance / p.span, stats)) return root;
  }
  // Certificates that decide most rays without the sequence (roots/exclusion): no root; or
  // exactly one, simple, with a sign change — where the count bisection below would refine
  // [0, 1] at once too.
  const BernsteinForm bernstein = bernstein_form(p);
  const int variations = certain_variations(bernstein);
  if (variations == 0) return std::nullopt;
  if (variations == 1 || any) {
    const double p_end = p(1.0);
    if ((p.c[0] < 0) != (p_end < 0) && p_end != 0 && certain_sign_change(p)) {
      ++stats.brackets;
      if (any) return Root{p.t0, p.span};
      if (variations == 1)
        return p.root_of(refine_sign_change(p, 0.0, 1.0, p.c[0], p_end, options_.tolerance / p.span, stats));
    }
  }
  // A shadow ray through another part of its surface: P's sign inside (0, 1) proves the root
  // without halving.
  if (any) {
    const InteriorSignChange inside = interior_sign_change(p);
    stats.steps += static_cast<uint64_t>(inside.tried);
    if (inside.found) {
      ++stats.brackets;
      return Root{p.t0, p.span};
    }
  }
  // Halving the Bernstein form decides most of the rest (two sheets, a ray between them, a
  // ray that grazes the surface) before any sequence is built.
  const BernsteinIsolation isolated = certain_first_isolation(bernstein, sturm_isolation_depth);
  stats.steps += static_cast<uint64_t>(isolated.halvings);
  if (isolated.kind == BernsteinIsolation::Kind::none) return std::nullopt;
  if (isolated.kind == BernsteinIsolation::Kind::one) {
    if (any) {
      ++stats.brackets;
      return Root{p.t0, p.span};
    }
    const double p_lo = p(isolated.lo), p_hi = p(isolated.hi);
    if ((p_lo < 0) != (p_hi < 0) && p_lo != 0 && p_hi != 0) {
      ++stats.brackets;
      return p.root_of(refine_sign_change(p, isolated.lo, isolated.hi, p_lo, p_hi,
                                          options_.tolerance / p.span, stats));
    }
  }
  // No root before the leaf the isolation stopped at (undecided, or one root whose ends'
  // signs do not show it): the sequence searches from there.
  return sequence_search(p, stats, any, isolated.lo);
}

std::optional<Root> SturmFinder::sequence_search(const RayPolynomial& p, EvalStats& stats,
                                                 bool any, double from) const {
  // What the certificates leave: the ray counts once in `fallbacks` (the object's --stats), the
  // figure that says how many rays pay for a sequence.
  ++stats.fallbacks;
  const double p_one = p(1.0);
  const bool end_sign_change = (p.c[0] < 0) != (p_one < 0) || p_one == 0;
  if (any && end_sign_change) {
    ++stats.brackets;
    return Root{p.t0, p.span};
  }
  const SturmSequence sturm(p);  // built only when the ends have not settled a shadow ray

  // Bisect on counts: keep (lo, hi] holding the first root, until it holds one root with a sign
  // change (→ Illinois) or is narrower than the tolerance (a double root, or a cluster).
  // A sign change of P itself is certain where the counts are not: in double, a high-degree
  // sequence's variations can fail to fall monotonically (Endraß's octic: 4, 3, 4, 3 across two
  // close roots), so a sign change between lo and the midpoint always sends the search left,
  // and one root's worth of count with a sign change is refined whatever the count says.
  // A bracket that narrows to the tolerance without a sign change is a double root only if P
  // nearly vanishes there; otherwise the count was rounding's (a phantom) and the search goes on
  // past it.
  const double tol = options_.tolerance / p.span;
  for (int restart = 0; restart <= p.degree; ++restart) {
    double lo = from, hi = 1;
    int v_lo = sturm.variations(lo), v_hi = sturm.variations(hi);
    double p_lo = p(lo), p_hi = p_one;
    // No root by the counts, unless P's own signs at the ends say otherwise (see below).
    if (v_lo - v_hi <= 0 && (p_lo < 0) == (p_hi < 0) && p_hi != 0) return std::nullopt;
    bool exhausted = true;
    for (int depth = 0; depth < options_.max_depth; ++depth) {
      const bool sign_change = (p_lo < 0) != (p_hi < 0);
      if (any && (sign_change || p_hi == 0)) {
        ++stats.brackets;
        return Root{p.t0, p.span};
      }
      if (v_lo - v_hi <= 1 && p_hi == 0) return Root{p.t_of(hi), 0};
      if (v_lo - v_hi <= 1 && sign_change) {
        ++stats.brackets;
        return p.root_of(refine_sign_change(p, lo, hi, p_lo, p_hi, tol, stats));
      }
      if (hi - lo <= tol) {
        exhausted = false;
        break;
      }
      const double m = 0.5 * (lo + hi);
      if (!(m > lo && m < hi)) {
        exhausted = false;
        break;
      }
      const int v_m = sturm.variations(m);
      const double p_m = p(m);
      ++stats.steps;
      if (v_lo - v_m >= 1 || (p_lo < 0) != (p_m < 0) || p_m == 0) {
        hi = m;
        v_hi = v_m;
        p_hi = p_m;
      } else {
        lo = m;
        v_lo = v_m;
        p_lo = p_m;
      }
    }
    if (exhausted) ++stats.budget_exhausted;
    if (!exhausted && !nearly_vanishes(p, 0.5 * (lo + hi))) {
      from = hi;  // a phantom root of the counts
      continue;
    }
    ++stats.brackets;
    if (any) return Root{p.t0, p.span};
    return Root{p.t_of(lo), (hi - lo) * p.span};
  }
  return std::nullopt;
}

namespace {

/// The lanes a wide certificate takes: the queries' polynomials with P(0) ≠ 0 of the first such
/// one's degree (≥ 1), as solve would take them to its certificates. polys[i] is set for the
/// lanes taken. `lanes` comes default-initialised (its arrays indeterminate: zeroing all of them
/// up front was an eighth of any_roots_restricted's own time); every value the certificates read
/// is set here, the lanes not taken to 0 as before — the rows past the degree they never read.
void fill_lanes(const RayQuery* const* queries, int count, double tolerance,
                PolynomialLanes& lanes, const RayPolynomial** polys) {
  lanes.degree = 0;
  lanes.active = 0;
  for (int i = 0; i < count && i < PolynomialLanes::lanes; ++i) {
    polys[i] = nullptr;
    const RayPolynomial* p = queries[i]->polynomial;
    if (!p || p->c[0] == 0 || p->degree < 1) continue;
    if (lanes.active == 0) lanes.degree = p->degree;
    if (p->degree != lanes.degree) continue;
    for (int k = 0; k <= p->degree; ++k) lanes.c[k][i] = p->c[static_cast<size_t>(k)];
    lanes.hint[i] = p->hint;
    lanes.tolerance[i] = tolerance / p->span;
    lanes.active |= 1u << i;
    polys[i] = p;
  }
  for (int i = 0; i < PolynomialLanes::lanes; ++i) {
    if ((lanes.active >> i) & 1u) continue;
    for (int k = 0; k <= lanes.degree; ++k) lanes.c[k][i] = 0;
    lanes.hint[i] = lanes.tolerance[i] = 0;
  }
}

}  // namespace

void SturmFinder::first_roots_restricted(const RayQuery* const* queries, int count,
                                         std::optional<Root>* roots,
                                         EvalStats* const* stats) const {
  PolynomialLanes lanes;  // fill_lanes sets what is read
  const RayPolynomial* polys[PolynomialLanes::lanes] = {};
  fill_lanes(queries, count, options_.tolerance, lanes, polys);
  // solve's steps in lanes: the hinted root; for the rays it leaves, no root, or one root with
  // a sign change refined from [0, 1], by the Bernstein certificate.
  const unsigned all = lanes.active;
  unsigned hinted_lanes = 0;
  for (int i = 0; i < count; ++i)
    if (polys[i] && polys[i]->hint > 0 && polys[i]->hint < 1) hinted_lanes |= 1u << i;
  lanes.active = all & hinted_lanes;
  HintedLanes hinted;
  hinted_first_roots(lanes, hinted);
  unsigned open = all;
  for (int i = 0; i < count; ++i)
    if ((lanes.active >> i) & 1u && hinted.outcome[i] != HintedOutcome::uncertified) open &= ~(1u << i);
  lanes.active = open;
  FirstLanes decided;
  certain_first_roots(lanes, decided);
  for (int i = 0; i < count; ++i) {
    EvalStats& s = *stats[i];
    const bool was_hinted = (hinted_lanes >> i) & 1u;
    if (!polys[i] || (was_hinted && hinted.outcome[i] == HintedOutcome::scalar)) {
      roots[i] = solve(*queries[i], s, false);
      continue;
    }
    if (was_hinted && hinted.outcome[i] == HintedOutcome::root) {
      ++s.coherent;  // restrict_to_ray's count
      ++s.brackets;
      s.refine_iterations += static_cast<uint64_t>(hinted.refine_iterations[i]);
      roots[i] = polys[i]->root_of(hinted.bracket[i]);
      continue;
    }
    if ((decided.none >> i) & 1u) {
      ++s.coherent;
      s.steps += static_cast<uint64_t>(decided.halvings[i]);
      roots[i] = std::nullopt;
      continue;
    }
    if (decided.refined.outcome[i] == HintedOutcome::root) {
      ++s.coherent;
      ++s.brackets;
      s.steps += static_cast<uint64_t>(decided.halvings[i]);
      s.refine_iterations += static_cast<uint64_t>(decided.refined.refine_iterations[i]);
      roots[i] = polys[i]->root_of(decided.refined.bracket[i]);
      continue;
    }
    // The lanes ran every certificate solve runs before the sequence (the isolation to its
    // full depth): the sequence decides, with the halvings the isolation counted.
    if (decided.refined.outcome[i] == HintedOutcome::uncertified) {
      ++s.coherent;
      s.steps += static_cast<uint64_t>(decided.halvings[i]);
      roots[i] = sequence_search(*polys[i], s, false, decided.from[i]);
      continue;
    }
    // The refinement needs the scalar path: the full search, without the hint that proved
    // nothing.
    RayPolynomial unhinted = *polys[i];
    unhinted.hint = std::numeric_limits<double>::quiet_NaN();
    RayQuery q = *queries[i];
    q.polynomial = &unhinted;
    roots[i] = solve(q, s, false);
  }
}

void SturmFinder::any_roots_restricted(const RayQuery* const* queries, int count, bool* any,
                                       EvalStats* const* stats) const {
  PolynomialLanes lanes;  // fill_lanes sets what is read
  const RayPolynomial* polys[PolynomialLanes::lanes] = {};
  fill_lanes(queries, count, options_.tolerance, lanes, polys);
  AnyLanes decided;
  certain_any_roots(lanes, decided);
  for (int i = 0; i < count; ++i) {
    EvalStats& s = *stats[i];
    if (!polys[i]) {
      any[i] = solve(*queries[i], s, true).has_value();
      continue;
    }
    if (decided.outcome[i] == AnyOutcome::undecided) {  // as in first_roots_restricted
      ++s.coherent;
      s.steps += static_cast<uint64_t>(decided.halvings[i]);
      any[i] = sequence_search(*polys[i], s, true, decided.from[i]).has_value();
      continue;
    }
    ++s.coherent;  // restrict_to_ray's count
    s.steps += static_cast<uint64_t>(decided.halvings[i]);
    any[i] = decided.outcome[i] == AnyOutcome::root;
    if (any[i]) ++s.brackets;
  }
}

std::optional<Root> SturmFinder::first_root(const RayQuery& q, EvalStats& stats) const {
  return solve(q, stats, false);
}

bool SturmFinder::any_root(const RayQuery& q, EvalStats& stats) const {
  return solve(q, stats, true).has_value();
}

}  // namespace zs
