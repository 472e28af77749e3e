// roots/adaptive: marching whose step follows the field — adaptive-march (steps from the
// proximity |g|/|g'| and the pixel footprint, after Singh & Narayanan 2010) and lipschitz-bisect
// (POV-Ray's isosurface search: recursive bisection with a Lipschitz exclusion test).
#pragma once

#include "roots/refine.h"
#include "roots/root_finder.h"

namespace zs {

/// Options of adaptive-march.
struct AdaptiveMarchOptions {
  double min_step = 1e-4;    ///< shortest step (object units)
  double max_step = 0.05;    ///< longest step (object units)
  double proximity = 0.5;    ///< step = proximity · |g|/|g'| before clamping (1 = a Newton step)
  double tolerance = 1e-9;   ///< Illinois refinement stops at this bracket width
  long max_steps = 100000;   ///< steps per ray; when used up the ray is a miss (and counted)
  long max_iterations = 100; ///< refinement budget per bracket
  Precision precision = Precision::double_;
};

/// Marches with step clamp(max(proximity·|g|/|g'|, pixel footprint at t), min_step, max_step):
/// short near the surface, long where g is large or a pixel is wide; g′ comes with g from one
/// Dual<T,1> evaluation. The first sign change is refined by Illinois. Misses tangent roots (no
/// sign change: the steps shrink towards the contact, then min_step steps over it) and features
/// thinner than the local step.
class AdaptiveMarch final : public RootFinder {
 public:
  explicit AdaptiveMarch(const AdaptiveMarchOptions& options) : options_(options) {}
  std::optional<Root> first_root(const RayQuery& query, EvalStats& stats) const override;
  bool any_root(const RayQuery& query, EvalStats& stats) const override;
  const AdaptiveMarchOptions& options() const { return options_; }

 private:
  template <class T>
  std::optional<Root> first(const RayQuery& query, EvalStats& stats) const;
  template <class T>
  bool any(const RayQuery& query, EvalStats& stats) const;

  AdaptiveMarchOptions options_;
};

/// Options of lipschitz-bisect.
struct LipschitzBisectOptions {
  /// L: the bound on |∇f| the search relies on. The registry's option defaults to 0, which
  /// `create` replaces by an estimate (lipschitz_bound: 1.5 × the largest |∇f| sampled over the
  /// bounds); POV-Ray's fixed 1.1 is no default here (it leaves most polynomials full of holes).
  double max_gradient = 1;
  double accuracy = 1e-5;     ///< spans narrower than this are leaves (object units)
  long max_steps = 10000;     ///< subdivisions per ray; when used up the ray is a miss (counted)
  Precision precision = Precision::double_;
};

/// POV-Ray's isosurface root search (Function_Find_Root_R, R. Suzuki): depth-first bisection of
/// [t0, t1], front half first. A span [a, b] whose end values have one sign σ is discarded when
/// σg(a) + σg(b) − L·|d|·(b − a) ≥ 0: with |g′| ≤ L·|d| the function cannot reach 0 inside.
/// A leaf (narrower than `accuracy`) with a sign change between finite values is the root;
/// a leaf without one that could not be discarded is a tangent contact or a near miss: no hit,
/// and the ray counts once in `unresolved` — except the leaves that join t0 with σg rising all
/// the way: a ray leaving the surface it starts on (a shadow ray), where σg rises from ~0 more
/// slowly than L allows and no halving of the leaf that holds t0 can exclude it. Guaranteed to
/// miss nothing only if L bounds |∇f|; unlike POV-Ray, a span with a sign change is never
/// discarded even if L is too small. A span
/// with NaN at both ends is skipped (one NaN end: searched, to reach the roots beside it). Every
/// span's slope |g(b) − g(a)|/((b − a)|d|) goes into EvalStats::max_slope, so a renderer can warn
/// when L was too small (holes possible) or far too large (slow). any_root stops at the first
/// sign change between finite values once Illinois (bisecting around NaN) confirms it.
class LipschitzBisect final : public RootFinder {
 public:
  explicit LipschitzBisect(const LipschitzBisectOptions& options) : options_(options) {}
  std::optional<Root> first_root(const RayQuery& query, EvalStats& stats) const override;
  bool any_root(const RayQuery& query, EvalStats& stats) const override;
  const LipschitzBisectOptions& options() const { return options_; }

 private:
  template <class T>
  std::optional<Root> search(const RayQuery& query, EvalStats& stats, bool any) const;

  LipschitzBisectOptions options_;
};

/// Registry entries "adaptive-march" and "lipschitz-bisect".
StrategyInfo adaptive_march_strategy();
StrategyInfo lipschitz_bisect_strategy();

}  // namespace zs
