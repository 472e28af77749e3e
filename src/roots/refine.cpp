#include "roots/refine.h"

#include <boost/math/tools/toms748_solve.hpp>

namespace zs {

const char* to_string(BracketRefiner refiner) {
  switch (refiner) {
    case BracketRefiner::illinois: return "illinois";
    case BracketRefiner::toms748: return "toms748";
    case BracketRefiner::newton: return "newton";
    case BracketRefiner::bisection: break;
  }
  return "bisection";
}

template <class T, class G>
std::optional<Bracket<T>> toms748(const G& g, Bracket<T> br, const RefineOptions& options,
                                  EvalStats& stats) {
  using namespace refine_detail;
  if (auto settled = settle_before_interpolating(g, br, options, stats)) return *settled;
  if (options.max_iterations < 1) {
    ++stats.budget_exhausted;
    return br;
  }
  const T tol = stop_width(br, options);
  // Boost moves a to every sample with the sign of g(a) and b to every other one, so the final
  // ends are the last samples of each sign; remember them to return their values. A NaN sample
  // is reported to Boost as an exact zero, which ends its iteration at once; the bracket is
  // then bisected from the start instead.
  Bracket<T> last = br;
  bool nonfinite = false;
  auto f = [&](T t) {
    const T v = g(t);
    ++stats.refine_iterations;
    if (!std::isfinite(v)) {
      nonfinite = true;
      return T(0);
    }
    if (v == 0 || same_sign(v, br.ga)) {
      last.a = t;
      last.ga = v;
    } else {
      last.b = t;
      last.gb = v;
    }
    return v;
  };
  auto done = [tol](T lo, T hi) { return hi - lo <= tol; };
  boost::uintmax_t budget = static_cast<boost::uintmax_t>(options.max_iterations);
  const auto [lo, hi] = boost::math::tools::toms748_solve(f, br.a, br.b, br.ga, br.gb, done, budget);
  if (nonfinite) {
    ++stats.fallbacks;
    return bisect(g, br, options, stats);
  }
  if (last.ga == 0) return Bracket<T>{last.a, last.a, last.ga, last.ga};
  // toms748_solve just stops when its budget is used up: only the returned count tells.
  if (budget >= static_cast<boost::uintmax_t>(options.max_iterations) && !done(lo, hi))
    ++stats.budget_exhausted;
  return last;
}

#define ZS_REFINER_INSTANTIATE(T)                                                              \
  template std::optional<Bracket<T>> bisect(const RayFunction<T>&, Bracket<T>,                \
                                            const RefineOptions&, EvalStats&);                \
  template std::optional<Bracket<T>> illinois(const RayFunction<T>&, Bracket<T>,              \
                                              const RefineOptions&, EvalStats&);              \
  template std::optional<Bracket<T>> toms748(const RayFunction<T>&, Bracket<T>,               \
                                             const RefineOptions&, EvalStats&);               \
  template std::optional<Bracket<T>> newton(const RayFunction<T>&, Bracket<T>,                \
                                            const RefineOptions&, EvalStats&);
ZS_REFINER_INSTANTIATE(float)
ZS_REFINER_INSTANTIATE(double)
#undef ZS_REFINER_INSTANTIATE

}  // namespace zs
