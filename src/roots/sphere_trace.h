// roots/sphere_trace: distance-bound marching — sphere-trace (Hart 1996) and
// relaxed-sphere-trace (Keinert et al. 2014), with a Lipschitz bound given or estimated.
#pragma once

#include <glm/vec3.hpp>

#include "roots/refine.h"
#include "roots/root_finder.h"

namespace zs {

/// Options of sphere-trace and relaxed-sphere-trace (resolved: lipschitz > 0).
struct SphereTraceOptions {
  double lipschitz = 1;       ///< L ≥ |∇f| inside the bounds; |g|/(L·|d|) is a safe step
  double epsilon = 1e-6;      ///< a sample with |g| < epsilon and |g|/(L·|d|) < epsilon is a hit
  long max_steps = 1000;      ///< steps per ray; when used up the ray is a miss (and counted)
  double omega = 1;           ///< over-relaxation factor in [1, 2); 1 = plain sphere tracing
  double tolerance = 1e-9;    ///< refinement of a crossed sign change stops at this width
  long max_iterations = 100;  ///< refinement budget
  Precision precision = Precision::double_;
};

/// Steps t += ω·|g|/(L·|d|) from t0. With ω = 1 (Hart 1996) a step never crosses the surface if L
/// bounds |∇f|. With ω > 1 (Keinert et al. 2014) a step whose unbounding sphere does not overlap
/// the previous one is taken back to the plain step, and ω drops to 1 for the rest of the ray.
/// Stops at |g| < epsilon: the hit is that sample (on the origin side), t_err the first-order
/// distance |g|/|secant slope of the last step| (at least |g|/(L·|d|); an estimate, not a bound).
/// A sign change between consecutive samples (L too small) is refined by Illinois instead.
/// Sees tangent roots as hits when they get within epsilon, and near misses too (ε-fattening);
/// grazing rays can use up max_steps. NaN samples give no distance: they are crossed in uniform
/// steps of (t1 − t0)/max_steps.
class SphereTrace final : public RootFinder {
 public:
  explicit SphereTrace(const SphereTraceOptions& options) : options_(options) {}
  std::optional<Root> first_root(const RayQuery& query, EvalStats& stats) const override;
  bool any_root(const RayQuery& query, EvalStats& stats) const override;
  const SphereTraceOptions& options() const { return options_; }

 private:
  template <class T>
  std::optional<Root> trace(const RayQuery& query, EvalStats& stats, bool any) const;

  SphereTraceOptions options_;
};

/// A Lipschitz bound estimated from samples of |∇f|.
struct LipschitzEstimate {
  double bound = 0;         ///< safety × max_gradient (1 when no finite gradient was seen)
  double max_gradient = 0;  ///< the largest |∇f| sampled
  int samples = 0;          ///< gradient evaluations
};

/// Samples |∇f| with Dual<double,3> at the (n+1)³ nodes of a grid over [lo, hi]. Not a proof:
/// |∇f| may peak between nodes, which `safety` (> 1) is meant to cover.
LipschitzEstimate estimate_lipschitz(const expr::Tape& field, const glm::dvec3& lo,
                                     const glm::dvec3& hi, double safety, int n = 16);

/// `given` if positive; else a bound estimated from the field over the bounds (times `safety`),
/// with a warning pushed to context.warnings naming `strategy` and its `option`, and the value
/// recorded in context.chosen under `option`.
double lipschitz_bound(double given, const StrategyContext& context, double safety,
                       const char* strategy, const char* option);

/// Registry entries "sphere-trace" and "relaxed-sphere-trace".
StrategyInfo sphere_trace_strategy(bool relaxed);

}  // namespace zs
