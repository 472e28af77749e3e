// core/stats: counters of the work a root finder does, summed per worker thread (counts and
// maxima: any order gives the same totals), so that totals do not depend on the thread count
// (docs/architecture.md §4).
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>

namespace zs {

/// Work counters for field evaluation and root finding.
struct EvalStats {
  uint64_t evals = 0;             ///< point evaluations of f (any number type but Dual<.,3>)
  uint64_t gradient_evals = 0;    ///< gradient evaluations (Dual<T,3>), one per shaded hit
  uint64_t steps = 0;             ///< marching steps along rays
  uint64_t refine_iterations = 0; ///< bracket refinement iterations (bisection, ...)
  uint64_t brackets = 0;          ///< sign-change brackets found
  uint64_t nonfinite = 0;         ///< evaluations that returned NaN or ±inf
  uint64_t budget_exhausted = 0;  ///< rays that hit a strategy's iteration limit
  uint64_t unresolved = 0;        ///< spans a certified strategy could not decide (tangent contacts)
  uint64_t fallbacks = 0;         ///< rays a strategy handed to its fallback method
  uint64_t coherent = 0;          ///< ray restrictions taken from a coherent (per-image) one
                                  ///< instead of a Jet evaluation (roots/coherent)
  uint64_t shadow_restrictions = 0;  ///< of those, shadow rays' (roots/pencil)
  uint64_t shadow_fallbacks = 0;     ///< shadow rays a pencil turned away (Jet evaluation)
  double max_slope = 0;           ///< largest |g'| a strategy observed (merged by max)

  /// Inline: a packet's rays merge their counters a few times each, and the call was 1.6 % of
  /// a marching frame.
  EvalStats& operator+=(const EvalStats& other) {
    evals += other.evals;
    gradient_evals += other.gradient_evals;
    steps += other.steps;
    refine_iterations += other.refine_iterations;
    brackets += other.brackets;
    nonfinite += other.nonfinite;
    budget_exhausted += other.budget_exhausted;
    unresolved += other.unresolved;
    fallbacks += other.fallbacks;
    coherent += other.coherent;
    shadow_restrictions += other.shadow_restrictions;
    shadow_fallbacks += other.shadow_fallbacks;
    max_slope = std::max(max_slope, other.max_slope);
    return *this;
  }
};

/// One line, "evals=… steps=…", for test failures and logs.
std::string to_string(const EvalStats& stats);

}  // namespace zs
