#include "roots/root_finder.h"

#include <fmt/format.h>

#include "core/error.h"

#include "roots/families.h"

namespace zs {

StrategyOptions StrategyInfo::resolve(const std::map<std::string, double>& given,
                                      const StrategyContext& context) const {
  StrategyOptions out;
  for (const auto& spec : options) {
    auto it = given.find(spec.name);
    if (it != given.end()) {
      out[spec.name] = it->second;
    } else {
      out[spec.name] = spec.scale == OptionScale::bounds
                           ? spec.default_value * context.bounds_diagonal
                           : spec.default_value;
    }
  }
  return out;
}

const OptionSpec* StrategyInfo::find_option(std::string_view option) const {
  for (const auto& spec : options)
    if (spec.name == option) return &spec;
  return nullptr;
}

const char* to_string(Precision precision) {
  return precision == Precision::single ? "float" : "double";
}

std::string StrategyInfo::cannot_serve(const expr::Tape& field) const {
  if (polynomial_only && !field.is_polynomial())
    return fmt::format("strategy '{}' needs a polynomial equation, and this one is not", name);
  if (max_degree > 0 && field.degree() > max_degree)
    return fmt::format("strategy '{}' serves degree {} at most, and this equation has degree {}",
                       name, max_degree, field.degree());
  return {};
}

const std::vector<StrategyInfo>& strategies() {
  // An explicit list rather than static self-registration: objects in static libraries that
  // nothing references are dropped by the linker, and the order here is the order users see.
  static const std::vector<StrategyInfo> all = [] {
    std::vector<StrategyInfo> list;
    append_march_strategies(list);
    append_adaptive_strategies(list);
    append_sphere_trace_strategies(list);
    append_interval_strategies(list);
    append_polynomial_strategies(list);
    return list;
  }();
  return all;
}

const StrategyInfo* find_strategy(std::string_view name) {
  for (const auto& info : strategies())
    if (info.name == name) return &info;
  return nullptr;
}

std::vector<std::string> strategy_names() {
  std::vector<std::string> names;
  for (const auto& info : strategies()) names.push_back(info.name);
  return names;
}

void RootFinder::first_roots(const WideRay*, int, WideResult*, EvalStats* const*) const {
  throw Error({}, "first_roots: this root finder has no wide path", ErrorKind::runtime);
}

void RootFinder::any_roots(const WideRay*, int, WideResult*, EvalStats* const*) const {
  throw Error({}, "any_roots: this root finder has no wide path", ErrorKind::runtime);
}

void RootFinder::first_roots_restricted(const RayQuery* const* queries, int count,
                                        std::optional<Root>* roots, EvalStats* const* stats) const {
  for (int i = 0; i < count; ++i) roots[i] = first_root(*queries[i], *stats[i]);
}

void RootFinder::any_roots_restricted(const RayQuery* const* queries, int count, bool* any,
                                      EvalStats* const* stats) const {
  for (int i = 0; i < count; ++i) any[i] = any_root(*queries[i], *stats[i]);
}

}  // namespace zs
