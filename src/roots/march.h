// roots/march: uniform marching with sign-change bracketing — the baseline family. One march
// loop, refined by bisection (march-bisect), Illinois, TOMS 748 or safeguarded Newton.
#pragma once

#include "roots/refine.h"
#include "roots/root_finder.h"

namespace zs {

/// Options of the uniform march strategies.
struct MarchOptions {
  double step = 0.01;         ///< marching step length in object units
  double tolerance = 1e-9;    ///< refinement stops when the bracket is this narrow
  long max_steps = 100000;    ///< more steps than this widen the step (and count the ray)
  BracketRefiner refiner = BracketRefiner::bisection;
  long max_iterations = 100;  ///< refinement budget (not used by bisection)
  Precision precision = Precision::double_;  ///< the number type g(t) is computed in
};

/// Uniform steps of `step` along [t0, t1]; the first sign change is refined to `tolerance`.
/// Misses roots closer together than a step, and double (tangent) roots, by design. NaN samples
/// carry no sign: a bracket is taken between finite samples, and kept only if refinement proves
/// a sign change between finite values.
class UniformMarch final : public RootFinder {
 public:
  explicit UniformMarch(const MarchOptions& options) : options_(options) {}
  std::optional<Root> first_root(const RayQuery& query, EvalStats& stats) const override;
  bool any_root(const RayQuery& query, EvalStats& stats) const override;
  bool has_wide_path() const override;
  void first_roots(const WideRay* rays, int count, WideResult* results,
                   EvalStats* const* stats) const override;
  void any_roots(const WideRay* rays, int count, WideResult* results,
                 EvalStats* const* stats) const override;
  const MarchOptions& options() const { return options_; }

 private:
  template <class T>
  std::optional<Root> first(const RayQuery& query, EvalStats& stats) const;
  template <class T>
  bool any(const RayQuery& query, EvalStats& stats) const;

  MarchOptions options_;
};

/// The names march-bisect had first; MarchOptions default to bisection.
using MarchBisectOptions = MarchOptions;
using MarchBisect = UniformMarch;

/// Registry entries "march-bisect", "march-illinois", "march-toms748", "march-newton".
StrategyInfo march_strategy(BracketRefiner refiner);
StrategyInfo march_bisect_strategy();

}  // namespace zs
