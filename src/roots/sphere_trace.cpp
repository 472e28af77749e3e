#include "roots/sphere_trace.h"

#include <cmath>

#include <fmt/format.h>

#include "roots/families.h"

namespace zs {

template <class T>
std::optional<Root> SphereTrace::trace(const RayQuery& q, EvalStats& stats, bool any) const {
  const RayFunction<T> g(q, stats);
  const T t0 = static_cast<T>(q.t0), t1 = static_cast<T>(q.t1);
  if (!(t1 >= t0)) return std::nullopt;
  const double slope_bound = options_.lipschitz * static_cast<double>(g.direction_length());
  const T scale = static_cast<T>(slope_bound);  // |g′| ≤ scale, so |g|/scale is a safe step
  const T epsilon = static_cast<T>(options_.epsilon);
  // The hit band: |g| < epsilon, and the distance bound |g|/scale < epsilon too. Where L < 1
  // (a polynomial at scale 1e-6: |g| ~ 1e-24 against a bounds-scaled epsilon ~ 1e-12) |g| alone
  // made every sample a hit; for L ≥ 1, distance fields included, nothing changes.
  const T band = scale < 1 && scale > 0 ? epsilon * scale : epsilon;
  // No distance from a NaN sample: the finest uniform step that still fits the step budget.
  const T nan_step = (t1 - t0) / static_cast<T>(options_.max_steps);
  const RefineOptions refine_options{options_.tolerance, options_.max_iterations};
  T omega = static_cast<T>(options_.omega);

  // The last finite sample; `adjacent` when it is the sample just before the current one.
  bool have_prev = false, adjacent = false;
  T t_prev = 0, g_prev = 0, r_prev = 0;
  T t = t0;
  T gt = g(t);
  for (long steps = 0;;) {
    if (!std::isnan(gt)) {
      const T r = std::abs(gt) / scale;
      if (omega > 1 && adjacent && r + r_prev < t - t_prev) {
        // The spheres at t_prev and t do not overlap: the relaxed step may have skipped a
        // surface. Back to the plain step from t_prev, and no more relaxation on this ray.
        omega = 1;
        if (steps == options_.max_steps) break;
        ++steps;
        t = t_prev + r_prev;
        gt = g(t);
        ++stats.steps;
        continue;
      }
      // An exact zero is inside the ε-band too: its error covers twice the band (see below).
      if (gt == 0) return Root{static_cast<double>(t), 2 * static_cast<double>(band / scale)};
      if (have_prev && (gt < 0) != (g_prev < 0)) {
        // The last step crossed the surface (L too small, or across NaN samples).
        ++stats.brackets;
        const Bracket<T> br{t_prev, t, g_prev, gt, !adjacent};
        if (any && !br.spans_nonfinite) return Root{static_cast<double>(t_prev), 0};
        if (auto refined = illinois(g, br, refine_options, stats)) {
          // As for an ε-hit below: the error covers twice the ε-band, by the bracket's secant.
          Root root = to_root(*refined);
          const double secant = std::abs((static_cast<double>(gt) - static_cast<double>(g_prev)) /
                                         (static_cast<double>(t) - static_cast<double>(t_prev)));
          if (secant > 0) root.t_err += 2 * static_cast<double>(band) / secant;
          return root;
        }
        // Narrowed onto a NaN boundary: no root there; trace on from t.
      } else if (std::abs(gt) < band) {
        // g still has the sign of every sample before: t is on the origin side. |g|/(L·|d|) is
        // only a lower bound on the distance to the surface; the secant slope of the last step
        // gives the first-order distance, which is larger wherever |g′| < L·|d|. Neither is a
        // guarantee (a near miss within epsilon has no root at all).
        double distance = static_cast<double>(r);
        double slope = static_cast<double>(scale);
        if (adjacent && std::abs(gt) < std::abs(g_prev)) {
          slope = std::abs((static_cast<double>(g_prev) - static_cast<double>(gt)) /
                           (static_cast<double>(t) - static_cast<double>(t_prev)));
          distance = std::max(distance, std::abs(static_cast<double>(gt)) / slope);
        }
        // The error also covers the ε-band, |g| < band, that this strategy calls "on the
        // surface": a ray spawned from the hit (a shadow ray) must start outside the band, or
        // its first sample is a hit again (surface acne). Twice the band, so that a spawn
        // point does not land on its edge, where rounding decides.
        return Root{static_cast<double>(t), distance + 2 * static_cast<double>(band) / slope};
      }
      have_prev = adjacent = true;
      t_prev = t;
      g_prev = gt;
      r_prev = r;
    } else {
      adjacent = false;
    }

    if (steps == options_.max_steps) break;
    ++steps;
    T next;
    if (std::isnan(gt)) {
      if (t >= t1) return std::nullopt;
      next = std::min(t + nan_step, t1);
    } else {
      if (t + r_prev >= t1) return std::nullopt;  // the sphere at t reaches past t1: no root
      next = std::min(t + omega * r_prev, t1);
    }
    if (!(next > t)) next = std::nextafter(t, t1);  // a step below the resolution of T
    t = next;
    gt = g(t);
    ++stats.steps;
  }
  ++stats.budget_exhausted;
  return std::nullopt;
}

std::optional<Root> SphereTrace::first_root(const RayQuery& q, EvalStats& stats) const {
  return options_.precision == Precision::single ? trace<float>(q, stats, false)
                                                 : trace<double>(q, stats, false);
}

bool SphereTrace::any_root(const RayQuery& q, EvalStats& stats) const {
  return (options_.precision == Precision::single ? trace<float>(q, stats, true)
                                                  : trace<double>(q, stats, true))
      .has_value();
}

LipschitzEstimate estimate_lipschitz(const expr::Tape& field, const glm::dvec3& lo,
                                     const glm::dvec3& hi, double safety, int n) {
  using D = Dual<double, 3>;
  LipschitzEstimate estimate;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k) {
        const glm::dvec3 p = lo + (hi - lo) * glm::dvec3(i, j, k) / static_cast<double>(n);
        const D f = field.eval<D>(D::variable(p.x, 0), D::variable(p.y, 1), D::variable(p.z, 2));
        ++estimate.samples;
        const double gradient = std::sqrt(f.d[0] * f.d[0] + f.d[1] * f.d[1] + f.d[2] * f.d[2]);
        if (std::isfinite(gradient)) estimate.max_gradient = std::max(estimate.max_gradient, gradient);
      }
  estimate.bound = estimate.max_gradient > 0 ? safety * estimate.max_gradient : 1;
  return estimate;
}

double lipschitz_bound(double given, const StrategyContext& context, double safety,
                       const char* strategy, const char* option) {
  if (given > 0) return given;
  std::string message;
  double bound = 1;
  if (context.field) {
    const LipschitzEstimate e =
        estimate_lipschitz(*context.field, context.box_lo, context.box_hi, safety);
    bound = e.bound;
    message = fmt::format(
        "{}: no '{}' given; estimated {:.4g} (largest |grad f| {:.4g} in {} samples over the "
        "bounds, times safety {:g}) — not a guarantee: surfaces can be missed where |grad f| is "
        "larger; set '{}' to silence this",
        strategy, option, bound, e.max_gradient, e.samples, safety, option);
  } else {
    message = fmt::format("{}: no '{}' given and no field to estimate it from; using 1", strategy,
                          option);
  }
  if (context.warnings) context.warnings->push_back(message);
  if (context.chosen) (*context.chosen)[option] = bound;
  return bound;
}

void append_sphere_trace_strategies(std::vector<StrategyInfo>& list) {
  list.push_back(sphere_trace_strategy(false));
  list.push_back(sphere_trace_strategy(true));
}

StrategyInfo sphere_trace_strategy(bool relaxed) {
  StrategyInfo info;
  info.name = relaxed ? "relaxed-sphere-trace" : "sphere-trace";
  info.summary = relaxed ? "sphere tracing over-relaxed by omega, with Keinert's overlap check"
                         : "sphere tracing (Hart 1996): steps |f|/L; for distance fields";
  info.options = {
      {"lipschitz", 0, 0, 1e12, OptionScale::absolute,
       "bound L on |grad f| inside the bounds (1 for a true distance field); 0 = estimate it by "
       "sampling the gradient over the bounds (not a guarantee: a warning says so)",
       false},
      {"safety", 1.5, 1, 1e6, OptionScale::absolute,
       "factor applied to an estimated Lipschitz bound (unused when lipschitz is given)", false},
      {"epsilon", 1e-6, 1e-15, 1e12, OptionScale::bounds,
       "a sample with |f| below this, and |f|/L below it too, is a hit (default: bounds diagonal × 1e-6)",
       false},
      {"max_steps", 1000, 1, 1e9, OptionScale::absolute,
       "steps per ray; when used up the ray is a miss (and counted)", true},
      {"tolerance", 1e-9, 0, 1e12, OptionScale::bounds,
       "refinement of a step that crossed the surface stops at this bracket width (default: "
       "bounds diagonal × 1e-9)",
       false},
      {"max_iterations", 100, 1, 1e6, OptionScale::absolute,
       "refinement evaluations per crossed step", true},
  };
  if (relaxed)
    info.options.push_back({"omega", 1.6, 1, 1.99, OptionScale::absolute,
                            "over-relaxation factor: steps are omega × the safe distance until "
                            "two unbounding spheres fail to overlap (1 = plain sphere tracing)",
                            false});
  info.create = [relaxed](const StrategyOptions& o,
                          const StrategyContext& context) -> std::unique_ptr<RootFinder> {
    SphereTraceOptions opt;
    opt.lipschitz = o.at("lipschitz");
    opt.epsilon = o.at("epsilon");
    opt.max_steps = static_cast<long>(o.at("max_steps"));
    opt.tolerance = o.at("tolerance");
    opt.max_iterations = static_cast<long>(o.at("max_iterations"));
    opt.omega = relaxed ? o.at("omega") : 1;
    opt.precision = context.precision;
    const char* name = relaxed ? "relaxed-sphere-trace" : "sphere-trace";
    opt.lipschitz = lipschitz_bound(opt.lipschitz, context, o.at("safety"), name, "lipschitz");
    return std::make_unique<SphereTrace>(opt);
  };
  return info;
}

}  // namespace zs
