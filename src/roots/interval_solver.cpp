#include "roots/interval_solver.h"

#include <array>
#include <cmath>

#include "math/interval.h"
#include "math/interval_dual.h"
#include "roots/families.h"
#include "roots/refine.h"
#include "roots/restrict.h"

namespace zs {
namespace {

/// g(t) = f(o + t·d) in precision T: at a point, over a span, and with its derivative over a span.
template <class T>
struct SpanField {
  const RayQuery& q;
  EvalStats& stats;

  T point(double t) const {
    const glm::dvec3 p = q.origin + t * q.direction;
    const T g = q.field->eval<T>(static_cast<T>(p.x), static_cast<T>(p.y), static_cast<T>(p.z));
    ++stats.evals;
    if (!std::isfinite(g)) ++stats.nonfinite;
    return g;
  }
  double operator()(double t) const { return static_cast<double>(point(t)); }

  /// An enclosure of o_i + [a, b]·d_i, computed in double intervals and rounded outward to T.
  static Interval<T> coordinate(double o, double d, double a, double b) {
    const Interval<double> x = Interval<double>(o) + Interval<double>(a, b) * Interval<double>(d);
    return Interval<T>::enclosing(x.lo, x.hi);
  }

  Interval<T> over(double a, double b) const {
    ++stats.evals;
    const Interval<T> g = q.field->eval<Interval<T>>(coordinate(q.origin.x, q.direction.x, a, b),
                                                     coordinate(q.origin.y, q.direction.y, a, b),
                                                     coordinate(q.origin.z, q.direction.z, a, b));
    // An enclosure that is undefined somewhere (log, sqrt of negatives) or unbounded (overflow)
    // counts as a non-finite evaluation, so the per-object warning reports it as for points.
    if (g.maybe_nan || !std::isfinite(g.lo) || !std::isfinite(g.hi)) ++stats.nonfinite;
    return g;
  }

  IntervalDual<T> over_with_slope(double a, double b) const {
    ++stats.evals;
    using D = IntervalDual<T>;
    auto var = [&](double o, double d) {
      return D(coordinate(o, d, a, b), Interval<T>::enclosing(d, d));
    };
    return q.field->eval<D>(var(q.origin.x, q.direction.x), var(q.origin.y, q.direction.y),
                            var(q.origin.z, q.direction.z));
  }
};

bool changes_sign(double ga, double gb) { return (ga < 0) != (gb < 0); }

struct Span {
  double a, b;
  int depth;
};

template <class T>
std::optional<Root> solve(const RayQuery& q, const IntervalOptions& opt, EvalStats& stats,
                          bool any) {
  if (!(q.t1 > q.t0)) return std::nullopt;
  const SpanField<T> g{q, stats};
  const uint64_t budget_end = stats.evals + static_cast<uint64_t>(opt.max_evals);
  std::array<Span, 64> stack;
  int top = 0;
  stack[static_cast<size_t>(top++)] = {q.t0, q.t1, 0};
  while (top > 0) {
    const Span s = stack[static_cast<size_t>(--top)];
    const double a = s.a, b = s.b;
    if (stats.evals >= budget_end) {
      ++stats.budget_exhausted;
      return Root{a, b - a};
    }
    if (g.over(a, b).excludes_zero()) continue;
    const bool leaf = b - a <= opt.tolerance || s.depth >= opt.max_depth ||
                      top + 2 > static_cast<int>(stack.size());
    bool monotone = false;
    if (!leaf) {
      const IntervalDual<T> slope = g.over_with_slope(a, b);
      monotone = slope.d.excludes_zero() && !slope.d.is_empty() && !slope.v.maybe_nan;
    }
    if (leaf || monotone) {
      const double ga = g(a);
      if (ga == 0) return Root{a, 0};
      const double gb = g(b);
      if (!std::isnan(ga) && !std::isnan(gb)) {
        if (gb == 0 || changes_sign(ga, gb)) {
          ++stats.brackets;
          if (any || gb == 0) return Root{gb == 0 ? b : a, gb == 0 ? 0 : b - a};
          // The shared refiner never ends a bracket on a NaN sample: when it can only narrow onto
          // one, the span holds no proven root and the search goes on past it.
          const RefineOptions refine_options{opt.tolerance, sign_change_refine_budget};
          if (auto refined = illinois(g, Bracket<double>{a, b, ga, gb}, refine_options, stats))
            return to_root(*refined);
          continue;
        }
        if (monotone) continue;  // monotone without a sign change: no root
      }
      if (leaf) {
        // 0 ∈ g([a, b]) at the tolerance without a sign change: a tangent contact, or a near
        // miss within the tolerance — they cannot be told apart here.
        ++stats.unresolved;
        return Root{a, b - a};
      }
    }
    const double m = 0.5 * (a + b);
    ++stats.steps;
    stack[static_cast<size_t>(top++)] = {m, b, s.depth + 1};
    stack[static_cast<size_t>(top++)] = {a, m, s.depth + 1};
  }
  return std::nullopt;
}

}  // namespace

std::optional<Root> IntervalFinder::first_root(const RayQuery& q, EvalStats& stats) const {
  return options_.precision == Precision::single ? solve<float>(q, options_, stats, false)
                                                 : solve<double>(q, options_, stats, false);
}

bool IntervalFinder::any_root(const RayQuery& q, EvalStats& stats) const {
  return (options_.precision == Precision::single ? solve<float>(q, options_, stats, true)
                                                  : solve<double>(q, options_, stats, true))
      .has_value();
}

StrategyInfo interval_strategy() {
  StrategyInfo info;
  info.name = "interval";
  info.summary =
      "interval arithmetic on ray spans: certified culling, monotone spans refined (any field)";
  info.options = {
      {"tolerance", 1e-9, 0, 1e12, OptionScale::bounds,
       "narrowest span and final bracket width; undecided spans this narrow count as tangent hits "
       "(default: bounds diagonal × 1e-9)",
       false},
      {"max_depth", 60, 1, 60, OptionScale::absolute, "subdivision levels per ray", true},
      {"max_evals", 20000, 16, 1e9, OptionScale::absolute,
       "evaluations per ray before the current span is reported as a hit (and the ray counted)",
       true},
  };
  info.create = [](const StrategyOptions& o, const StrategyContext& c) -> std::unique_ptr<RootFinder> {
    IntervalOptions opt;
    opt.tolerance = o.at("tolerance");
    opt.max_depth = static_cast<int>(o.at("max_depth"));
    opt.max_evals = static_cast<long>(o.at("max_evals"));
    opt.precision = c.precision;
    return std::make_unique<IntervalFinder>(opt);
  };
  return info;
}

void append_interval_strategies(std::vector<StrategyInfo>& list) {
  list.push_back(interval_strategy());
}

}  // namespace zs
