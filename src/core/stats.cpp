#include "core/stats.h"

#include <algorithm>

#include <fmt/format.h>

namespace zs {

EvalStats& EvalStats::operator+=(const EvalStats& other) {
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

std::string to_string(const EvalStats& s) {
  return fmt::format("evals={} gradient_evals={} steps={} refine_iterations={} brackets={} "
                     "nonfinite={} budget_exhausted={} unresolved={} fallbacks={} coherent={} max_slope={} "
                     "shadow_restrictions={} shadow_fallbacks={}",
                     s.evals, s.gradient_evals, s.steps, s.refine_iterations, s.brackets,
                     s.nonfinite, s.budget_exhausted, s.unresolved, s.fallbacks, s.coherent, s.max_slope,
                     s.shadow_restrictions, s.shadow_fallbacks);
}

}  // namespace zs
