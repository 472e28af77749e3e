// roots/refine: what every bracketing strategy shares — g(t) restricted to a ray in float or
// double, sign-change brackets, the bracket refiners (bisection, Illinois, TOMS 748, safeguarded
// Newton) and the loop that turns a stream of brackets into a first root or a shadow answer.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include "math/dual.h"
#include "roots/root_finder.h"

namespace zs {

/// A query's ray in T (float or double): the origin and direction every evaluation of g(t) =
/// f(o + t·d) in T starts from, one by one (RayFunction) or in blocks (roots/ray_batch).
template <class T>
struct RayIn {
  explicit RayIn(const RayQuery& query)
      : ox(static_cast<T>(query.origin.x)),
        oy(static_cast<T>(query.origin.y)),
        oz(static_cast<T>(query.origin.z)),
        dx(static_cast<T>(query.direction.x)),
        dy(static_cast<T>(query.direction.y)),
        dz(static_cast<T>(query.direction.z)) {}
  T ox, oy, oz, dx, dy, dz;
};

/// What one evaluation of g that gave `g` counts: one in `evals`, and one in `nonfinite` when
/// g is NaN or ±inf.
template <class T>
void count_evaluation(EvalStats& stats, T g) {
  ++stats.evals;
  if (!std::isfinite(g)) ++stats.nonfinite;
}

/// g(t) = f(origin + t·direction) computed in T (float or double). Every evaluation — value
/// alone or value and derivative — counts once in `evals`; a NaN or ±inf value counts in
/// `nonfinite`. Lives on the stack for one ray.
template <class T>
class RayFunction {
 public:
  RayFunction(const RayQuery& query, EvalStats& stats)
      : field_(*query.field), stats_(stats), ray_(query) {}

  /// g(t).
  T operator()(T t) const {
    const RayIn<T>& r = ray_;
    const T g = field_.eval<T>(r.ox + t * r.dx, r.oy + t * r.dy, r.oz + t * r.dz);
    count_evaluation(stats_, g);
    return g;
  }

  /// g(t) and g′(t) from Dual<T,1> seeded with x = o + t·d, x′ = d (one evaluation).
  Dual<T, 1> with_derivative(T t) const {
    using D = Dual<T, 1>;
    const RayIn<T>& r = ray_;
    const Dual<T, 1> g = field_.eval<D>(D(r.ox + t * r.dx, {r.dx}), D(r.oy + t * r.dy, {r.dy}),
                                        D(r.oz + t * r.dz, {r.dz}));
    count_evaluation(stats_, g.v);
    return g;
  }

  /// |direction|: a slope bound L on |∇f| bounds |g′| by L·|direction|.
  T direction_length() const {
    return std::sqrt(ray_.dx * ray_.dx + ray_.dy * ray_.dy + ray_.dz * ray_.dz);
  }
  EvalStats& stats() const { return stats_; }

 private:
  const expr::Tape& field_;
  EvalStats& stats_;
  RayIn<T> ray_;
};

/// A span [a, b] of the ray in which g changes sign: g(a) and g(b) have opposite signs, or one of
/// them is exactly 0 (then a == b marks an exact root). g(a) is never NaN; ±inf carries a sign.
template <class T>
struct Bracket {
  T a, b;
  T ga, gb;
  bool spans_nonfinite = false;  ///< a NaN sample lay strictly between a and b: unproven
};

/// Whether g changes sign from ga to gb (neither NaN), counting an exact zero at b as a change.
template <class T>
bool changes_sign(T ga, T gb) {
  return gb == 0 || (ga < 0) != (gb < 0);
}

/// Entering f's domain (log, sqrt of negatives): the sign change between the domain's edge in
/// (t_nan, tb] and the finite sample g(tb) = gb, if there is one. g(t_nan) is NaN; the edge is
/// located by bisection on NaN to `tolerance`, since a root may lie closer to it than a step.
template <class G, class T>
std::optional<Bracket<T>> domain_entry(const G& g, T t_nan, T tb, T gb, T tolerance) {
  T lo = t_nan, hi = tb;  // g(lo) NaN, g(hi) finite
  for (int k = 0; k < 64 && hi - lo > tolerance; ++k) {
    const T m = lo + (hi - lo) / 2;
    if (!(m > lo && m < hi)) break;
    if (std::isnan(g(m))) lo = m;
    else hi = m;
  }
  if (hi == tb) return std::nullopt;
  const T ge = g(hi);
  if (ge == 0) return Bracket<T>{hi, hi, ge, ge};
  if (std::isnan(ge) || !changes_sign(ge, gb)) return std::nullopt;
  return Bracket<T>{hi, tb, ge, gb};
}

/// The bracket's root as the interface reports it: t at the end nearest the origin, t_err the
/// width (0 for an exact zero).
template <class T>
Root to_root(const Bracket<T>& br) {
  if (br.ga == 0) return Root{static_cast<double>(br.a), 0};
  if (br.gb == 0) return Root{static_cast<double>(br.b), 0};
  return Root{static_cast<double>(br.a), static_cast<double>(br.b) - static_cast<double>(br.a)};
}

/// The bracket refiners.
enum class BracketRefiner { bisection, illinois, toms748, newton };

/// "bisection", "illinois", "toms748", "newton".
const char* to_string(BracketRefiner refiner);

/// When a refiner stops.
struct RefineOptions {
  double tolerance = 1e-9;    ///< stop once the bracket is at most this wide (t units)
  long max_iterations = 100;  ///< evaluation budget (Illinois, TOMS 748, Newton; bisection
                              ///< needs none): when used up, the bracket so far is returned
                              ///< and the ray counted in budget_exhausted
};

/// The width below which a bracket around a or b cannot usefully shrink in T: two ulps.
template <class T>
T resolution(T a, T b) {
  return 2 * std::numeric_limits<T>::epsilon() * std::max(std::abs(a), std::abs(b));
}

// Every refiner takes a bracket (Bracket::a < b, or an exact zero) and a function G with
// `T operator()(T)` (Newton also `Dual<T,1> with_derivative(T)`), counts each evaluation in
// refine_iterations, and returns the final bracket — or nullopt when the far end could only be
// narrowed onto a NaN boundary (no proven sign change: never a fake hit). Refiners other than
// bisection hand a bracket whose values they cannot use (±inf ends, NaN samples) to bisection
// and count the ray in `fallbacks`.

/// Bisection: halves the bracket until it is `tolerance` wide or the midpoint is no longer
/// representable; a NaN midpoint shrinks the far side (the near end stays proven).
template <class T, class G>
std::optional<Bracket<T>> bisect(const G& g, Bracket<T> br, const RefineOptions& options,
                                 EvalStats& stats);

/// Illinois variant of regula falsi (Dowell & Jarratt 1971): the false-position point, with the
/// value kept at an end halved whenever that end is retained twice in a row, which restores
/// superlinear convergence (order ≈ 1.44) where plain regula falsi stalls.
template <class T, class G>
std::optional<Bracket<T>> illinois(const G& g, Bracket<T> br, const RefineOptions& options,
                                   EvalStats& stats);

/// TOMS 748 (Alefeld, Potra & Shi 1995) through boost::math::tools::toms748_solve, given the
/// known end values; a budget used up (returned max_iter) counts the ray in budget_exhausted.
/// Defined in refine.cpp (keeping Boost out of this header) for G = RayFunction<float|double>.
template <class T, class G>
std::optional<Bracket<T>> toms748(const G& g, Bracket<T> br, const RefineOptions& options,
                                  EvalStats& stats);

/// Newton on g′ from Dual<T,1>, safeguarded as in rtsafe (Numerical Recipes §9.4): a step that
/// leaves the bracket, or is not at most half the step before last, becomes a bisection step
/// (the ray counts once in `fallbacks`). Once the step is below tolerance/2, the next sample
/// is placed just past the predicted root so the bracket closes from both sides.
template <class T, class G>
std::optional<Bracket<T>> newton(const G& g, Bracket<T> br, const RefineOptions& options,
                                 EvalStats& stats);

/// The refiner `kind` applied to `br`.
template <class T, class G>
std::optional<Bracket<T>> refine(BracketRefiner kind, const G& g, const Bracket<T>& br,
                                 const RefineOptions& options, EvalStats& stats) {
  switch (kind) {
    case BracketRefiner::illinois: return illinois(g, br, options, stats);
    case BracketRefiner::toms748: return toms748(g, br, options, stats);
    case BracketRefiner::newton: return newton(g, br, options, stats);
    case BracketRefiner::bisection: break;
  }
  return bisect(g, br, options, stats);
}

/// The first root from a bracket source: `next()` yields brackets in ray order (nullopt when
/// done); the first one `refine` confirms is the answer. A refinement that fails (NaN boundary)
/// lets the source go on past that bracket.
template <class T, class Next, class Refine>
std::optional<Root> first_root_of(Next&& next, Refine&& refine_bracket) {
  while (std::optional<Bracket<T>> br = next()) {
    if (std::optional<Bracket<T>> refined = refine_bracket(*br)) return to_root(*refined);
  }
  return std::nullopt;
}

/// Whether a bracket source yields a root: a sign change between finite samples settles it
/// without refinement; one across NaN samples must be refined to count.
template <class T, class Next, class Refine>
bool any_root_of(Next&& next, Refine&& refine_bracket) {
  while (std::optional<Bracket<T>> br = next()) {
    if (!br->spans_nonfinite || refine_bracket(*br)) return true;
  }
  return false;
}

// bisect, illinois and newton are defined below (any G); toms748 only in refine.cpp. All four
// are instantiated there for the ray functions of both precisions.
#define ZS_REFINER_EXTERN(T)                                                                    \
  extern template std::optional<Bracket<T>> bisect(const RayFunction<T>&, Bracket<T>,          \
                                                   const RefineOptions&, EvalStats&);          \
  extern template std::optional<Bracket<T>> illinois(const RayFunction<T>&, Bracket<T>,        \
                                                     const RefineOptions&, EvalStats&);        \
  extern template std::optional<Bracket<T>> toms748(const RayFunction<T>&, Bracket<T>,         \
                                                    const RefineOptions&, EvalStats&);         \
  extern template std::optional<Bracket<T>> newton(const RayFunction<T>&, Bracket<T>,          \
                                                   const RefineOptions&, EvalStats&);
ZS_REFINER_EXTERN(float)
ZS_REFINER_EXTERN(double)
#undef ZS_REFINER_EXTERN

// ---- definitions ----------------------------------------------------------------------------

namespace refine_detail {

/// Neither NaN, both nonzero: g has the sign of the reference.
template <class T>
bool same_sign(T g, T reference) {
  return (g < 0) == (reference < 0);
}

template <class T>
T stop_width(const Bracket<T>& br, const RefineOptions& options) {
  return std::max(static_cast<T>(options.tolerance), resolution(br.a, br.b));
}

template <class T>
std::optional<Bracket<T>> exact_end(const Bracket<T>& br) {
  if (br.ga == 0) return Bracket<T>{br.a, br.a, br.ga, br.ga};
  if (br.gb == 0) return Bracket<T>{br.b, br.b, br.gb, br.gb};
  return std::nullopt;
}

/// What the interpolating refiners (Illinois, TOMS 748, Newton) settle before interpolating: an
/// end where g = 0 is the root, and a bracket with a non-finite end is bisected instead (counted
/// as a fallback), since interpolation needs finite values at both ends. Empty: interpolate.
template <class T, class G>
std::optional<std::optional<Bracket<T>>> settle_before_interpolating(const G& g, const Bracket<T>& br,
                                                                     const RefineOptions& options,
                                                                     EvalStats& stats) {
  if (auto exact = exact_end(br)) return std::optional<std::optional<Bracket<T>>>(std::in_place, exact);
  if (br.spans_nonfinite || !std::isfinite(br.ga) || !std::isfinite(br.gb)) {
    ++stats.fallbacks;
    return std::optional<std::optional<Bracket<T>>>(std::in_place, bisect(g, br, options, stats));
  }
  return std::nullopt;
}

}  // namespace refine_detail

template <class T, class G>
std::optional<Bracket<T>> bisect(const G& g, Bracket<T> br, const RefineOptions& options,
                                 EvalStats& stats) {
  using namespace refine_detail;
  if (auto exact = exact_end(br)) return exact;
  const T tol = stop_width(br, options);
  // Invariant: g(a) is a proven sign (never NaN) and [a, b] holds a sign change or a NaN point;
  // g(b) may be NaN while the far side is unexplored.
  while (br.b - br.a > tol) {
    const T m = br.a + (br.b - br.a) / 2;
    if (!(m > br.a && m < br.b)) break;
    const T gm = g(m);
    ++stats.refine_iterations;
    if (gm == 0) return Bracket<T>{m, m, gm, gm};
    if (std::isnan(gm) || !same_sign(gm, br.ga)) {
      br.b = m;
      br.gb = gm;
    } else {
      br.a = m;
      br.ga = gm;
    }
  }
  if (std::isnan(br.gb)) return std::nullopt;  // converged onto a NaN boundary, not a root
  br.spans_nonfinite = false;
  return br;
}

template <class T, class G>
std::optional<Bracket<T>> illinois(const G& g, Bracket<T> br, const RefineOptions& options,
                                   EvalStats& stats) {
  using namespace refine_detail;
  if (auto settled = settle_before_interpolating(g, br, options, stats)) return *settled;
  const T tol = stop_width(br, options);
  T fa = br.ga, fb = br.gb;  // working values, halved by the Illinois rule
  int moved = 0;             // -1: a moved last, +1: b moved last
  for (long iterations = 0; br.b - br.a > tol; ++iterations) {
    if (iterations == options.max_iterations) {
      ++stats.budget_exhausted;
      break;
    }
    // False position: fa and fb have opposite signs, so fa/(fa − fb) ∈ [0, 1]. As in Brent's
    // method, a point is kept at least tol/2 inside the bracket: when the interpolation puts
    // the root closer to an end than that, the sample at tol/2 lands beyond it and the bracket
    // closes, instead of creeping up on the end (or rounding onto it).
    const T margin = tol / 2;
    T c = br.a + (br.b - br.a) * (fa / (fa - fb));
    if (!std::isfinite(c)) c = br.a + (br.b - br.a) / 2;
    c = std::clamp(c, br.a + margin, br.b - margin);
    if (!(c > br.a && c < br.b)) {
      c = br.a + (br.b - br.a) / 2;
      if (!(c > br.a && c < br.b)) break;
    }
    const T gc = g(c);
    ++stats.refine_iterations;
    if (gc == 0) return Bracket<T>{c, c, gc, gc};
    if (!std::isfinite(gc)) {
      ++stats.fallbacks;
      return bisect(g, br, options, stats);
    }
    if (same_sign(gc, br.ga)) {
      br.a = c;
      br.ga = fa = gc;
      if (moved == -1) fb /= 2;  // b retained twice
      moved = -1;
    } else {
      br.b = c;
      br.gb = fb = gc;
      if (moved == +1) fa /= 2;  // a retained twice
      moved = +1;
    }
  }
  return br;
}

template <class T, class G>
std::optional<Bracket<T>> newton(const G& g, Bracket<T> br, const RefineOptions& options,
                                 EvalStats& stats) {
  using namespace refine_detail;
  if (auto settled = settle_before_interpolating(g, br, options, stats)) return *settled;
  const T tol = stop_width(br, options);
  // Start at the false-position point: as good as a Newton step, and free.
  T x = br.a + (br.b - br.a) * (br.ga / (br.ga - br.gb));
  if (!(x > br.a && x < br.b)) x = br.a + (br.b - br.a) / 2;
  T step_before_last = br.b - br.a, last_step = br.b - br.a;
  bool safeguarded = false;
  for (long iterations = 0;; ++iterations) {
    if (iterations == options.max_iterations) {
      ++stats.budget_exhausted;
      break;
    }
    const Dual<T, 1> gx = g.with_derivative(x);
    ++stats.refine_iterations;
    if (gx.v == 0) {
      if (safeguarded) ++stats.fallbacks;
      return Bracket<T>{x, x, gx.v, gx.v};
    }
    if (!std::isfinite(gx.v)) {
      ++stats.fallbacks;
      return bisect(g, br, options, stats);
    }
    if (same_sign(gx.v, br.ga)) {
      br.a = x;
      br.ga = gx.v;
    } else {
      br.b = x;
      br.gb = gx.v;
    }
    if (br.b - br.a <= tol) break;
    // x is now an end of the bracket; the interior lies in direction `inward`.
    const T inward = x == br.a ? T(1) : T(-1);
    const T length = -inward * gx.v / gx.d[0];  // the Newton step, measured inward
    T next;
    if (std::isfinite(length) && length > 0 && length < br.b - br.a &&
        2 * length <= step_before_last) {
      // Near convergence the Newton step is below the tolerance, but the bracket still has one
      // far end: step past the predicted root (by the step again, at least tol/2) so the next
      // sample lands on the other side and the bracket is at most tol wide.
      const T taken = 2 * length <= tol ? std::max(2 * length, tol / 2) : length;
      next = x + inward * taken;
      step_before_last = last_step;
      last_step = taken;
    } else {
      next = br.a + (br.b - br.a) / 2;
      step_before_last = last_step;
      last_step = (br.b - br.a) / 2;
      safeguarded = true;
    }
    if (!(next > br.a && next < br.b)) break;
    x = next;
  }
  if (safeguarded) ++stats.fallbacks;
  return br;
}

}  // namespace zs
