#include "roots/adaptive.h"

#include <array>
#include <cmath>

#include <fmt/format.h>

#include "roots/families.h"
#include "roots/sphere_trace.h"

namespace zs {
namespace {

/// Samples g (with g′) at steps adapted to the field and yields each sign change in turn.
/// NaN samples carry no sign; across them the step keeps its last length.
template <class T>
class AdaptiveBrackets {
 public:
  AdaptiveBrackets(const RayFunction<T>& g, const RayQuery& q, const AdaptiveMarchOptions& opt)
      : g_(g), opt_(opt), t0_(static_cast<T>(q.t0)), t1_(static_cast<T>(q.t1)) {
    // Lengths in object units become t units by dividing by |d|.
    const double length = static_cast<double>(g.direction_length());
    min_step_ = static_cast<T>(opt.min_step / length);
    max_step_ = static_cast<T>(std::max(opt.max_step, opt.min_step) / length);
    spread_ = static_cast<T>(q.spread / length);
    t_offset_ = static_cast<T>(q.t_offset);
    h_ = max_step_;
    done_ = !(t1_ > t0_) || !(min_step_ > 0);
  }

  std::optional<Bracket<T>> operator()() {
    if (done_) return std::nullopt;
    if (!started_) {
      started_ = true;
      t_ = t0_;
      const Dual<T, 1> g0 = g_.with_derivative(t_);
      last_finite_ = !std::isnan(g0.v);
      ta_ = t_;
      ga_ = g0.v;
      dg_ = g0.d[0];
      if (ga_ == 0) return Bracket<T>{ta_, ta_, ga_, ga_};
    }
    while (t_ < t1_) {
      if (steps_ == opt_.max_steps) {
        ++g_.stats().budget_exhausted;
        break;
      }
      ++steps_;
      if (last_finite_) h_ = step_after(t_, ga_, dg_);  // else: keep the last step length
      T tb = std::min(t_ + h_, t1_);
      if (!(tb > t_)) tb = std::nextafter(t_, t1_);  // a step below the resolution of T
      const Dual<T, 1> gb = g_.with_derivative(tb);
      ++g_.stats().steps;
      const T t_before = t_;
      t_ = tb;
      last_finite_ = !std::isnan(gb.v);
      if (!last_finite_) {
        skipped_ |= !std::isnan(ga_);
        continue;
      }
      const Bracket<T> br{ta_, tb, ga_, gb.v, skipped_};
      ta_ = tb;
      ga_ = gb.v;
      dg_ = gb.d[0];
      skipped_ = false;
      if (std::isnan(br.ga)) {  // the first finite sample
        if (ga_ == 0) return Bracket<T>{ta_, ta_, ga_, ga_};
        // A root may lie between the edge of f's domain (log, sqrt of negatives) and this
        // sample, closer than a step: locate the edge by bisection on NaN.
        if (auto entry = domain_entry(g_, t_before, tb, ga_, static_cast<T>(opt_.tolerance))) {
          ++g_.stats().brackets;
          return entry;
        }
        continue;
      }
      if (changes_sign(br.ga, br.gb)) {
        ++g_.stats().brackets;
        return br;
      }
    }
    done_ = true;
    return std::nullopt;
  }

 private:
  /// A fraction of the first-order distance |g|/|g′| to the surface (the proximity measure),
  /// but no shorter than the pixel footprint at t (detail below it is not seen), clamped.
  T step_after(T t, T g, T dg) const {
    T h = static_cast<T>(opt_.proximity) * std::abs(g / dg);  // +inf where g′ = 0
    if (std::isnan(h)) h = max_step_;                          // a NaN derivative
    h = std::max(h, spread_ * (t_offset_ + t));
    return std::clamp(h, min_step_, max_step_);
  }

  const RayFunction<T>& g_;
  const AdaptiveMarchOptions& opt_;
  T t0_, t1_;
  T min_step_ = 0, max_step_ = 0, spread_ = 0, t_offset_ = 0;
  T h_ = 0;               // the last step length
  T t_ = 0;               // the last sample
  T ta_ = 0, ga_ = 0, dg_ = 0;  // the last finite sample (ga_ NaN before the first)
  long steps_ = 0;
  bool last_finite_ = false, skipped_ = false, started_ = false, done_ = false;
};

}  // namespace

template <class T>
std::optional<Root> AdaptiveMarch::first(const RayQuery& q, EvalStats& stats) const {
  const RayFunction<T> g(q, stats);
  const RefineOptions refine_options{options_.tolerance, options_.max_iterations};
  return first_root_of<T>(AdaptiveBrackets<T>(g, q, options_), [&](const Bracket<T>& br) {
    return illinois(g, br, refine_options, stats);
  });
}

template <class T>
bool AdaptiveMarch::any(const RayQuery& q, EvalStats& stats) const {
  const RayFunction<T> g(q, stats);
  const RefineOptions refine_options{options_.tolerance, options_.max_iterations};
  return any_root_of<T>(AdaptiveBrackets<T>(g, q, options_), [&](const Bracket<T>& br) {
    return bisect(g, br, refine_options, stats);
  });
}

std::optional<Root> AdaptiveMarch::first_root(const RayQuery& q, EvalStats& stats) const {
  return options_.precision == Precision::single ? first<float>(q, stats) : first<double>(q, stats);
}

bool AdaptiveMarch::any_root(const RayQuery& q, EvalStats& stats) const {
  return options_.precision == Precision::single ? any<float>(q, stats) : any<double>(q, stats);
}

template <class T>
std::optional<Root> LipschitzBisect::search(const RayQuery& q, EvalStats& stats, bool any) const {
  const RayFunction<T> g(q, stats);
  const T t0 = static_cast<T>(q.t0), t1 = static_cast<T>(q.t1);
  if (!(t1 > t0)) return std::nullopt;
  const double length = static_cast<double>(g.direction_length());
  const T slope_bound = static_cast<T>(options_.max_gradient * length);  // bounds |g′|
  const T accuracy = static_cast<T>(options_.accuracy / length);         // in t units

  struct Span {
    T a, b, ga, gb;
    int depth;
  };
  // Depth-first, front half on top: at most one pending back half per level, plus the current.
  constexpr int max_depth = 64;  // 2^-64 of a span is below the resolution of double
  std::array<Span, max_depth + 2> stack;
  int top = 0;
  const T g0 = g(t0);
  if (g0 == 0) return Root{static_cast<double>(t0), 0};
  stack[top++] = Span{t0, t1, g0, g(t1), 0};

  long subdivisions = 0;
  bool unresolved = false, bracketed = false;
  // The leaves visited so far (in t order) that join at t0 with σg rising: the ray leaving
  // the surface it starts on (a shadow ray), which no halving of a leaf holding t0 excludes.
  T rising_to = t0;
  while (top > 0) {
    const Span s = stack[--top];
    const T width = s.b - s.a;
    const bool finite = std::isfinite(s.ga) && std::isfinite(s.gb);
    if (finite) {
      const double slope = std::abs(static_cast<double>(s.gb) - static_cast<double>(s.ga)) /
                           (static_cast<double>(width) * length);
      stats.max_slope = std::max(stats.max_slope, slope);
    }
    // NaN at both ends: nothing to go by, and subdividing a NaN region down to the accuracy
    // would cost (b − a)/accuracy evaluations. Skipped (an island of definition strictly
    // inside is lost); a span with one NaN end is searched, so roots next to the NaN boundary
    // are not.
    if (std::isnan(s.ga) && std::isnan(s.gb)) continue;
    const bool proven = !std::isnan(s.ga) && !std::isnan(s.gb) && changes_sign(s.ga, s.gb);
    if (!proven && finite) {
      // Lipschitz exclusion: σg ≥ (σg(a) + σg(b) − L|d|(b − a))/2 on [a, b].
      const T sigma = s.ga < 0 ? T(-1) : T(1);
      if (sigma * s.ga + sigma * s.gb - slope_bound * width >= 0) continue;
    }
    if (proven) {
      if (!bracketed) ++stats.brackets;
      bracketed = true;
      // A shadow ray needs only some root: refine this sign change (Illinois, which bisects
      // around NaN samples) rather than search the spans in front. A sign change between
      // finite ends can still straddle a NaN gap; then search the span as usual.
      if (any && illinois(g, Bracket<T>{s.a, s.b, s.ga, s.gb},
                          RefineOptions{static_cast<double>(accuracy), 100}, stats))
        return Root{static_cast<double>(s.a), static_cast<double>(width)};
    }
    const T m = s.a + width / 2;
    if (!(width > accuracy) || s.depth == max_depth || !(m > s.a && m < s.b)) {
      if (proven) return to_root(Bracket<T>{s.a, s.b, s.ga, s.gb});
      // Not excluded, no sign change: a tangent contact or a near miss, unless the leaf
      // continues the rise of σg from t0 (it survived because L exceeds the slope there, and
      // a contact at the ray's start is the surface the ray leaves).
      if (finite) {
        const bool rising = s.a == rising_to && (s.ga < 0 ? s.ga > s.gb : s.gb > s.ga);
        if (rising) rising_to = s.b;
        else unresolved = true;
      }
      continue;
    }
    if (subdivisions == options_.max_steps) {
      ++stats.budget_exhausted;
      return std::nullopt;
    }
    ++subdivisions;
    const T gm = g(m);
    ++stats.steps;
    stack[top++] = Span{m, s.b, gm, s.gb, s.depth + 1};
    stack[top++] = Span{s.a, m, s.ga, gm, s.depth + 1};
  }
  if (unresolved) ++stats.unresolved;
  return std::nullopt;
}

std::optional<Root> LipschitzBisect::first_root(const RayQuery& q, EvalStats& stats) const {
  return options_.precision == Precision::single ? search<float>(q, stats, false)
                                                 : search<double>(q, stats, false);
}

bool LipschitzBisect::any_root(const RayQuery& q, EvalStats& stats) const {
  return (options_.precision == Precision::single ? search<float>(q, stats, true)
                                                  : search<double>(q, stats, true))
      .has_value();
}

void append_adaptive_strategies(std::vector<StrategyInfo>& list) {
  list.push_back(adaptive_march_strategy());
  list.push_back(lipschitz_bisect_strategy());
}

StrategyInfo adaptive_march_strategy() {
  StrategyInfo info;
  info.name = "adaptive-march";
  info.summary =
      "steps adapted to |g|/|g'| and the pixel footprint, first sign change, Illinois refinement";
  info.options = {
      {"min_step", 1.0 / 8192, 1e-12, 1e12, OptionScale::bounds,
       "shortest step, taken near the surface (default: bounds diagonal / 8192)", false},
      {"max_step", 1.0 / 64, 1e-12, 1e12, OptionScale::bounds,
       "longest step, taken far from the surface (default: bounds diagonal / 64)", false},
      {"proximity", 0.5, 0.001, 4, OptionScale::absolute,
       "step as a fraction of the first-order distance |g|/|g'| to the surface (1 = a full "
       "Newton step; smaller is safer)",
       false},
      {"tolerance", 1e-9, 0, 1e12, OptionScale::bounds,
       "refinement stops at this bracket width (default: bounds diagonal × 1e-9)", false},
      {"max_steps", 100000, 1, 1e9, OptionScale::absolute,
       "steps per ray; when used up the ray is a miss (and counted)", true},
      {"max_iterations", 100, 1, 1e6, OptionScale::absolute,
       "refinement evaluations per bracket; when used up the bracket so far is the hit (and the "
       "ray is counted)",
       true},
  };
  info.create = [](const StrategyOptions& o,
                   const StrategyContext& context) -> std::unique_ptr<RootFinder> {
    AdaptiveMarchOptions opt;
    opt.min_step = o.at("min_step");
    opt.max_step = o.at("max_step");
    opt.proximity = o.at("proximity");
    opt.tolerance = o.at("tolerance");
    opt.max_steps = static_cast<long>(o.at("max_steps"));
    opt.max_iterations = static_cast<long>(o.at("max_iterations"));
    opt.precision = context.precision;
    return std::make_unique<AdaptiveMarch>(opt);
  };
  return info;
}

namespace {

/// Lipschitz bisection is only as good as its bound (POV-Ray's isosurface advice): a slope seen
/// above it may have left holes, and one far below it means a lower bound would be faster.
std::vector<std::string> check_lipschitz_bound(const StrategyOptions& options,
                                               const EvalStats& stats) {
  const auto bound = options.find("max_gradient");
  if (bound == options.end()) return {};
  if (stats.max_slope > bound->second)
    return {fmt::format("the largest gradient found was {:.4g}, but max_gradient is {:.4g}: the "
                        "surface may have holes; raise max_gradient",
                        stats.max_slope, bound->second)};
  if (stats.max_slope > 0 && stats.max_slope < bound->second / 4)
    return {fmt::format("the largest gradient found was {:.4g}, far below max_gradient {:.4g}: "
                        "a lower bound would render faster",
                        stats.max_slope, bound->second)};
  return {};
}

}  // namespace

StrategyInfo lipschitz_bisect_strategy() {
  StrategyInfo info;
  info.name = "lipschitz-bisect";
  info.summary =
      "POV-Ray isosurface search: front-first bisection, spans excluded by a gradient bound";
  info.options = {
      {"max_gradient", 0, 0, 1e12, OptionScale::absolute,
       "claimed bound L on |grad f| inside the bounds; too small leaves holes, too large is slow "
       "(the largest slope seen is reported); 0: estimated from |grad f| sampled over the "
       "bounds (times 1.5), with a warning, and shown as max_gradient in the strategy's label "
       "and --stats — POV-Ray's fixed default 1.1 leaves most polynomial surfaces full of holes",
       false},
      {"accuracy", 1e-5, 1e-15, 1e12, OptionScale::bounds,
       "bisection stops at spans this short (default: bounds diagonal × 1e-5)", false},
      {"max_steps", 10000, 1, 1e9, OptionScale::absolute,
       "subdivisions per ray; when used up the ray is a miss (and counted)", true},
  };
  info.create = [](const StrategyOptions& o,
                   const StrategyContext& context) -> std::unique_ptr<RootFinder> {
    LipschitzBisectOptions opt;
    opt.max_gradient =
        lipschitz_bound(o.at("max_gradient"), context, 1.5, "lipschitz-bisect", "max_gradient");
    opt.accuracy = o.at("accuracy");
    opt.max_steps = static_cast<long>(o.at("max_steps"));
    opt.precision = context.precision;
    return std::make_unique<LipschitzBisect>(opt);
  };
  info.check_render = check_lipschitz_bound;
  return info;
}

}  // namespace zs
