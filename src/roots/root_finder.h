// roots/root_finder: the one interface every root-finding strategy implements, and the registry
// that finds a strategy by name with its typed options (docs/architecture.md §1, §5).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "core/stats.h"
#include "expr/expr.h"

namespace zs {

struct RayPolynomial;  // roots/restrict.h
struct WideRay;        // roots/march_wide.h
struct WideResult;

/// The univariate problem g(t) = f(origin + t·direction) for t in [t0, t1], in the object's own
/// frame. The origin is already moved close to the bounds, so t0 is usually 0.
struct RayQuery {
  const expr::Tape* field = nullptr;
  glm::dvec3 origin{0};
  glm::dvec3 direction{0};
  double t0 = 0;
  double t1 = 0;
  /// Footprint of the ray: a pixel at local parameter t is about spread·(t_offset + t) wide
  /// (object units, |direction| = 1); spread = 0 when unknown (shadow rays, tests).
  double spread = 0;
  double t_offset = 0;  ///< the world ray's t at local t = 0 (distance from the eye)
  /// The field restricted to [t0, t1], when a coherent restriction already computed it
  /// (roots/coherent); the polynomial strategies then skip their Jet evaluation.
  const RayPolynomial* polynomial = nullptr;
};

/// A root of g. The root lies in [t, t + t_err]; t is the end of the final bracket nearest the
/// ray origin, so origin + t·direction is on the side of the surface the ray came from.
struct Root {
  double t = 0;
  double t_err = 0;
};

/// A root-finding strategy. Implementations are immutable after construction and shared by all
/// threads; per-ray work is counted in the caller's EvalStats.
class RootFinder {
 public:
  virtual ~RootFinder() = default;
  /// The first root of g in [t0, t1], if any.
  virtual std::optional<Root> first_root(const RayQuery& query, EvalStats& stats) const = 0;
  /// Whether g has any root in [t0, t1] (shadow rays): may stop before refining.
  virtual bool any_root(const RayQuery& query, EvalStats& stats) const = 0;
  /// Whether first_roots serves this finder (the uniform march, any refiner and precision,
  /// roots/march_wide; docs/architecture.md §7).
  virtual bool has_wide_path() const { return false; }
  /// first_root for up to max_wide_rays rays at once, each over its runs (roots/march_wide.h);
  /// called only where has_wide_path() is true.
  virtual void first_roots(const WideRay* rays, int count, WideResult* results,
                           EvalStats* const* stats) const;
  /// any_root for up to max_wide_rays rays at once, each over its runs; where has_wide_path().
  virtual void any_roots(const WideRay* rays, int count, WideResult* results,
                         EvalStats* const* stats) const;
  /// first_root for queries[0 .. count) (count ≤ 8) whose restrictions are known
  /// (query.polynomial: a camera packet's coherent polynomials): roots[i], and the work counted
  /// in *stats[i], are first_root's for *queries[i]. A strategy may settle them together
  /// (sturm, roots/polynomial_wide); this default asks first_root query by query.
  virtual void first_roots_restricted(const RayQuery* const* queries, int count,
                                      std::optional<Root>* roots, EvalStats* const* stats) const;
  /// any_root for queries[0 .. count) (count ≤ 8) whose restrictions are known (a light's
  /// shadow rays of a packet, through its line pencil): any[i] and *stats[i] are any_root's.
  virtual void any_roots_restricted(const RayQuery* const* queries, int count, bool* any,
                                    EvalStats* const* stats) const;
};

/// How an option's default is expressed.
enum class OptionScale {
  absolute,  ///< the default is used as is
  bounds,    ///< the default is multiplied by the object's bounds diagonal
};

/// A typed numeric option of a strategy, with its default and valid range (inclusive).
struct OptionSpec {
  std::string name;
  double default_value = 0;
  double min = 0;
  double max = 0;
  OptionScale scale = OptionScale::absolute;
  std::string help;
  bool integer = false;  ///< only whole numbers are valid
};

/// The number type a strategy computes g(t) in.
enum class Precision { single, double_ };

/// "float" or "double".
const char* to_string(Precision precision);

/// Option values by name, every option of the strategy present (defaults filled in).
using StrategyOptions = std::map<std::string, double>;

/// What a strategy may know about the object it serves when it is created.
struct StrategyContext {
  double bounds_diagonal = 1;  ///< length of the diagonal of the object's bounds box
  glm::dvec3 box_lo{-1}, box_hi{1};   ///< a box (object space) containing the bounds
  const expr::Tape* field = nullptr;  ///< the field, valid during `create` only (e.g. to
                                      ///< estimate a Lipschitz bound; RayQuery carries it later)
  Precision precision = Precision::double_;
  std::vector<std::string>* warnings = nullptr;  ///< where to report choices made at creation
  /// Where `create` records an option value it chose itself (an estimated Lipschitz bound for an
  /// option given as 0), so that labels, --stats and StrategyInfo::check_render see the value
  /// the strategy runs with; null: not recorded.
  StrategyOptions* chosen = nullptr;
};

/// A registered strategy: its name, a one-line summary, its options, what fields it can serve
/// and its factory.
struct StrategyInfo {
  std::string name;
  std::string summary;
  std::vector<OptionSpec> options;
  std::function<std::unique_ptr<RootFinder>(const StrategyOptions&, const StrategyContext&)> create;
  bool polynomial_only = false;  ///< serves only polynomial f (restriction to the ray by jets)
  int max_degree = 0;            ///< highest degree served; 0 = no limit
  /// The brick resolution (geom/bricks) measured to pay for this strategy in double precision;
  /// 0: interval culling stays off unless the command asks for it.
  int automatic_bricks = 0;
  /// Warnings about one object's finished render, from its options and the work the strategy
  /// counted (e.g. a claimed bound that the slopes seen exceed); null: nothing to check.
  std::function<std::vector<std::string>(const StrategyOptions&, const EvalStats&)> check_render;

  /// Why this strategy cannot serve `field`, or "" when it can.
  std::string cannot_serve(const expr::Tape& field) const;

  /// The option values for `given` (name → value, already range-checked by the caller), with
  /// every missing option set to its default scaled by `context`.
  StrategyOptions resolve(const std::map<std::string, double>& given,
                          const StrategyContext& context) const;
  const OptionSpec* find_option(std::string_view option) const;
};

/// Every strategy zeroset knows, in a fixed order.
const std::vector<StrategyInfo>& strategies();

/// The strategy called `name`, or nullptr.
const StrategyInfo* find_strategy(std::string_view name);

/// Names of all strategies, for "did you mean" and help texts.
std::vector<std::string> strategy_names();

}  // namespace zs
