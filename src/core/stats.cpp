#include "core/stats.h"

#include <algorithm>

#include <fmt/format.h>

namespace zs {

std::string to_string(const EvalStats& s) {
  return fmt::format("evals={} gradient_evals={} steps={} refine_iterations={} brackets={} "
                     "nonfinite={} budget_exhausted={} unresolved={} fallbacks={} coherent={} max_slope={} "
                     "shadow_restrictions={} shadow_fallbacks={}",
                     s.evals, s.gradient_evals, s.steps, s.refine_iterations, s.brackets,
                     s.nonfinite, s.budget_exhausted, s.unresolved, s.fallbacks, s.coherent, s.max_slope,
                     s.shadow_restrictions, s.shadow_fallbacks);
}

}  // namespace zs
