// adaptive-march and lipschitz-bisect against functions with known roots; their step and
// evaluation counts against what the step rule and the Lipschitz exclusion imply.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "roots/adaptive.h"
#include "roots/root_finder.h"
#include "roots/sphere_trace.h"
#include "univariate.h"

namespace zs {
namespace {

using testing_support::Univariate;

AdaptiveMarch adaptive(double min_step, double max_step, double tolerance = 1e-12,
                       Precision precision = Precision::double_) {
  AdaptiveMarchOptions o;
  o.min_step = min_step;
  o.max_step = max_step;
  o.tolerance = tolerance;
  o.precision = precision;
  return AdaptiveMarch(o);
}

LipschitzBisect lipschitz(double max_gradient, double accuracy,
                          Precision precision = Precision::double_, long max_steps = 10000) {
  return LipschitzBisect(LipschitzBisectOptions{max_gradient, accuracy, max_steps, precision});
}

// ---- adaptive-march -------------------------------------------------------------------------

TEST(AdaptiveMarch, SqrtTwoInDoubleAndFloat) {
  Univariate g("x^2 - 2", 0, 3);
  EvalStats stats;
  auto root = adaptive(1e-3, 0.25).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, std::sqrt(2.0), 1e-12);
  EXPECT_LE(root->t, std::sqrt(2.0));
  EXPECT_LE(root->t_err, 1e-12);
  EvalStats single;
  root = adaptive(1e-3, 0.25, 1e-12, Precision::single).first_root(g.query, single);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, std::sqrt(2.0), 1e-6);
}

TEST(AdaptiveMarch, StepsFollowTheProximityRule) {
  // g = x − 5, |g′| = 1, proximity 0.5: the step is min(1, |t − 5|/2) until it falls to
  // min_step 0.01: t = 0, 1, 2, 3, 4, 4.5, 4.75, 4.875, 4.9375, 4.96875, 4.984375 (step 0.0078
  // → 0.01), 4.994375 (→ 0.01), 5.004375: 12 steps where a uniform march at min_step takes 500.
  Univariate g("x - 5", 0, 10);
  EvalStats stats;
  auto root = adaptive(0.01, 1).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, 5, 1e-12);
  EXPECT_EQ(stats.steps, 12u);
  EXPECT_EQ(stats.brackets, 1u);
  EXPECT_EQ(stats.evals, 13 + stats.refine_iterations);
  EXPECT_LE(stats.refine_iterations, 2u);  // Illinois on a linear function: exact at once
}

TEST(AdaptiveMarch, PixelFootprintLengthensFarSteps) {
  // The same with a footprint of 0.1·t: from t = 4 the footprint (0.4, 0.45, 0.495) beats the
  // proximity step: t = 0, 1, 2, 3, 4, 4.5, 4.95, 5.445: 7 steps.
  Univariate g("x - 5", 0, 10);
  g.query.spread = 0.1;
  EvalStats stats;
  auto root = adaptive(0.01, 1).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, 5, 1e-12);
  EXPECT_EQ(stats.steps, 7u);
}

TEST(AdaptiveMarch, FirstOfSeveralRoots) {
  Univariate g("(x - 1.1) * (x - 2.2) * (x - 3.3)", 0, 4);
  EvalStats stats;
  auto root = adaptive(1e-3, 0.3).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, 1.1, 1e-11);
}

TEST(AdaptiveMarch, NoRootAndRootPastT1) {
  EvalStats stats;
  Univariate none("x^2 + 1", 0, 1);
  EXPECT_FALSE(adaptive(1e-3, 0.1).first_root(none.query, stats));
  Univariate past("x - 1.001", 0, 1);
  EXPECT_FALSE(adaptive(1e-3, 0.1).first_root(past.query, stats));
  EXPECT_FALSE(adaptive(1e-3, 0.1).any_root(past.query, stats));
}

TEST(AdaptiveMarch, TangentRootIsMissed) {
  // Near (x − 0.77)² the steps shrink to min_step, which then steps over the contact: g never
  // changes sign.
  Univariate g("(x - 0.77)^2", 0, 2);
  EvalStats stats;
  EXPECT_FALSE(adaptive(1e-3, 0.1).first_root(g.query, stats));
  EXPECT_EQ(stats.brackets, 0u);
}

TEST(AdaptiveMarch, NaNRegionIsSkipped) {
  Univariate g("sqrt(x - 0.5) - 0.5", 0, 1);
  EvalStats stats;
  auto root = adaptive(1e-3, 0.1).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, 0.75, 1e-11);
  EXPECT_GT(stats.nonfinite, 0u);
  Univariate gap("(x - 1) / sqrt((x - 1)^2 - 0.01)", 0, 2);
  EXPECT_FALSE(adaptive(1e-3, 0.1).first_root(gap.query, stats));
  EXPECT_FALSE(adaptive(1e-3, 0.1).any_root(gap.query, stats));
}

TEST(AdaptiveMarch, RootJustInsideTheDomainIsFound) {
  // NaN for x < 0.45, root at 0.4501, first finite sample at 0.5 already positive: found by
  // locating the domain's edge (stress case log-negative: 14% of the pixels were missed).
  Univariate g("sqrt(x - 0.45) - 0.01", 0, 1);
  EvalStats stats;
  auto root = adaptive(0.1, 0.1).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, 0.4501, 1e-9);
}

TEST(AdaptiveMarch, MaxStepsMakesAMissAndCountsIt) {
  Univariate g("x - 5", 0, 10);
  AdaptiveMarchOptions o;
  o.min_step = 0.01;
  o.max_step = 1;
  o.max_steps = 5;  // the root needs 12 (above)
  EvalStats stats;
  EXPECT_FALSE(AdaptiveMarch(o).first_root(g.query, stats));
  EXPECT_EQ(stats.budget_exhausted, 1u);
  EXPECT_EQ(stats.steps, 5u);
}

// ---- lipschitz-bisect -----------------------------------------------------------------------

TEST(LipschitzBisect, SqrtTwoToTheAccuracyInDoubleAndFloat) {
  Univariate g("x^2 - 2", 0, 3);  // |g′| ≤ 6 on [0, 3]
  for (Precision p : {Precision::double_, Precision::single}) {
    EvalStats stats;
    auto root = lipschitz(6, 1e-6, p).first_root(g.query, stats);
    ASSERT_TRUE(root) << to_string(p);
    EXPECT_LE(root->t, std::sqrt(2.0) + 1e-7) << to_string(p);
    EXPECT_GE(root->t + root->t_err, std::sqrt(2.0) - 1e-7) << to_string(p);
    EXPECT_LE(root->t_err, 1e-6) << to_string(p);
    EXPECT_LE(stats.max_slope, 6) << to_string(p);
  }
}

TEST(LipschitzBisect, OneSubdivisionPerLevelOnALine) {
  // g = x − 0.3, L = 1 = the true slope: each span's half without the root is excluded
  // (|g(a)| + |g(b)| − (b − a) = 2·distance to the root ≥ 0), so the search subdivides once per
  // level: widths 1/2 … 2^-10 = accuracy, 10 subdivisions, 12 evaluations.
  Univariate g("x - 0.3", 0, 1);
  EvalStats stats;
  auto root = lipschitz(1, 1.0 / 1024).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_LE(root->t, 0.3);
  EXPECT_GE(root->t + root->t_err, 0.3);
  EXPECT_EQ(stats.steps, 10u);
  EXPECT_EQ(stats.evals, 12u);
  EXPECT_DOUBLE_EQ(stats.max_slope, 1);
}

TEST(LipschitzBisect, FirstOfSeveralRoots) {
  Univariate g("(x - 1.1) * (x - 2.2) * (x - 3.3)", 0, 4);  // |g′| ≤ 13.31 on [0, 4]
  EvalStats stats;
  auto root = lipschitz(14, 1e-9).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, 1.1, 1e-9);
}

TEST(LipschitzBisect, NoRootIsExcludedAtOnce) {
  // x² + 1 on [0, 1] with L = 2: 1 + 2 − 2·1 ≥ 0, the whole span goes on two evaluations.
  Univariate g("x^2 + 1", 0, 1);
  EvalStats stats;
  EXPECT_FALSE(lipschitz(2, 1e-6).first_root(g.query, stats));
  EXPECT_EQ(stats.evals, 2u);
  Univariate past("x - 1.001", 0, 1);
  EXPECT_FALSE(lipschitz(1, 1e-6).first_root(past.query, stats));
  EXPECT_FALSE(lipschitz(1, 1e-6).any_root(past.query, stats));
}

TEST(LipschitzBisect, TangentRootIsUnresolvedNotAHit) {
  // (x − 0.77)² touches 0 without a sign change: spans near 0.77 cannot be excluded, the leaves
  // there have no sign change, and the ray counts as unresolved.
  Univariate g("(x - 0.77)^2", 0, 2);  // |g′| ≤ 2.46 on [0, 2]
  EvalStats stats;
  EXPECT_FALSE(lipschitz(2.5, 1e-4).first_root(g.query, stats));
  EXPECT_EQ(stats.unresolved, 1u);
  EXPECT_EQ(stats.budget_exhausted, 0u);
}

TEST(LipschitzBisect, TooSmallMaxGradientShowsInMaxSlope) {
  // g = 10x − 5 has slope 10 everywhere; with L = 2 the search still finds the sign change
  // (never discarded) and reports the slope it saw, for the renderer's "holes possible" warning.
  Univariate g("10*x - 5", 0, 1);
  EvalStats stats;
  auto root = lipschitz(2, 1e-6).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, 0.5, 1e-6);
  EXPECT_GT(stats.max_slope, 2);
  EXPECT_DOUBLE_EQ(stats.max_slope, 10);
  // Too small an L does lose roots that come in pairs: a bump of height 0.25 − 0.21 between
  // 0.3 and 0.7 (slope ≤ 0.8) is excluded with L = 0.1 and found with L = 1.
  Univariate pair("(x - 0.5)^2 - 0.04", 0, 1);
  EvalStats low, high;
  EXPECT_FALSE(lipschitz(0.1, 1e-6).first_root(pair.query, low));
  EXPECT_EQ(low.max_slope, 0);  // g(0) = g(1): the one span it looked at shows no slope at all
  auto first = lipschitz(1, 1e-6).first_root(pair.query, high);
  ASSERT_TRUE(first);
  EXPECT_NEAR(first->t, 0.3, 1e-6);
}

TEST(LipschitzBisect, NaNRegionIsSkipped) {
  Univariate g("sqrt(x - 0.5) - 0.6", 0, 1);  // root at 0.86
  EvalStats stats;
  auto root = lipschitz(10, 1e-9).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, 0.86, 1e-9);
  EXPECT_GT(stats.nonfinite, 0u);
  Univariate gap("(x - 1) / sqrt((x - 1)^2 - 0.01)", 0, 2);
  EXPECT_FALSE(lipschitz(10, 1e-6).first_root(gap.query, stats));
  EXPECT_FALSE(lipschitz(10, 1e-6).any_root(gap.query, stats));
}

TEST(LipschitzBisect, AnyRootRefinesTheFirstProvenSignChange) {
  // g(0) < 0 < g(1): no search for earlier roots; the sign change is confirmed by Illinois,
  // exact at once on a line.
  Univariate g("x - 0.3", 0, 1);
  EvalStats stats;
  EXPECT_TRUE(lipschitz(1, 1e-9).any_root(g.query, stats));
  EXPECT_EQ(stats.steps, 0u);
  EXPECT_EQ(stats.evals, 3u);
}

TEST(AdaptiveFamily, AnyRootAgreesWithFirstRoot) {
  const char* fields[] = {"x^2 - 0.5",   "x^2 + 1",          "(x - 0.77)^2", "cos(3*x)",
                          "x - 1.001",   "sqrt(x - 0.5) - 0.5", "exp(x) - 2",
                          "(x - 1) / sqrt((x - 1)^2 - 0.01)"};
  for (const char* f : fields) {
    Univariate g(f, 0, 1);
    EvalStats stats;
    EXPECT_EQ(adaptive(1e-3, 0.05).first_root(g.query, stats).has_value(),
              adaptive(1e-3, 0.05).any_root(g.query, stats))
        << f;
    EXPECT_EQ(lipschitz(4, 1e-6).first_root(g.query, stats).has_value(),
              lipschitz(4, 1e-6).any_root(g.query, stats))
        << f;
  }
}

TEST(AdaptiveFamily, RegisteredWithScaledDefaults) {
  const StrategyInfo* a = find_strategy("adaptive-march");
  const StrategyInfo* l = find_strategy("lipschitz-bisect");
  ASSERT_NE(a, nullptr);
  ASSERT_NE(l, nullptr);
  const StrategyContext context{4.0};
  const StrategyOptions ao = a->resolve({}, context);
  EXPECT_DOUBLE_EQ(ao.at("min_step"), 4.0 / 8192);
  EXPECT_DOUBLE_EQ(ao.at("max_step"), 4.0 / 64);
  const StrategyOptions lo = l->resolve({{"max_gradient", 3}}, context);
  EXPECT_DOUBLE_EQ(lo.at("accuracy"), 4e-5);
  Univariate g("x - 0.3", 0, 1);
  for (auto* info : {a, l}) {
    EvalStats stats;
    auto root = info->create(info->resolve({{"max_gradient", 3}}, context), context)
                    ->first_root(g.query, stats);
    ASSERT_TRUE(root) << info->name;
    EXPECT_NEAR(root->t, 0.3, 1e-4) << info->name;
  }
}

/// The registry entry checks its own bound after a render (StrategyInfo::check_render): a slope
/// above max_gradient may have left holes, one far below it wastes time, in between is quiet.
TEST(LipschitzBisect, RenderCheckWarnsAboutTheBound) {
  const StrategyInfo* info = find_strategy("lipschitz-bisect");
  ASSERT_TRUE(info && info->check_render);
  const StrategyOptions options{{"max_gradient", 8.0}};
  EvalStats stats;
  stats.max_slope = 9;
  auto warnings = info->check_render(options, stats);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("may have holes; raise max_gradient"), std::string::npos) << warnings[0];
  stats.max_slope = 1.5;
  warnings = info->check_render(options, stats);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("far below max_gradient 8"), std::string::npos) << warnings[0];
  stats.max_slope = 5;
  EXPECT_TRUE(info->check_render(options, stats).empty());
  // Strategies without a claimed bound check nothing.
  EXPECT_FALSE(find_strategy("adaptive-march")->check_render);
}


// ---- lipschitz-bisect on a torus --------------------------------------------------------------

/// The ring torus R = 1, r = 0.5 about the y axis, in its box [±1.5] × [±0.5] × [±1.5] (the
/// constants 0.75 = R² − r² and 0.25 = r² are exact). Its gradient is
/// ∇f = 4(ρ² + R² − r²)·p − 8R²·(x, 0, z), so |∇f| ≤ 4(ρ² + 0.75)ρ + 8s with ρ² ≤ 4.75 and
/// s² = x² + z² ≤ 4.5 in the box: 22·√4.75 + 8·√4.5 = 64.9 < 65 is a true Lipschitz bound.
struct Torus {
  expr::Tape tape = expr::compile("(x^2 + y^2 + z^2 + 0.75)^2 - 4*(x^2 + z^2)", SourceLoc{"test", 1, 1});
  static constexpr double bound = 65;
  static constexpr double R = 1, r = 0.5;
  RayQuery ray(glm::dvec3 origin, glm::dvec3 direction, double t1) const {
    RayQuery q;
    q.field = &tape;
    q.origin = origin;
    q.direction = direction;
    q.t0 = 0;
    q.t1 = t1;
    return q;
  }
};

TEST(LipschitzBisect, RaysLeavingTheTorusLeaveNothingUnresolved) {
  // Shadow rays: from a point of the outer half of the tube (|v| < π/2), a hair off the surface
  // as the renderer spawns them (by the rounding error of the hit), along the outward normal, which only moves away from the tube.
  // σg rises from ~1e-9 more slowly than L allows, so the leaf holding t0 is never excluded; it
  // is the surface the ray leaves, not a tangent contact (issue 19: 14,187 of them on a plain
  // torus, one per shadow ray).
  const Torus torus;
  int rays = 0;
  for (double v : {-1.4, -0.7, 0.0, 0.7, 1.4})
    for (double u : {0.0, 0.9, 2.1, 3.0, 4.4, 5.5}) {
      const glm::dvec3 n(std::cos(v) * std::cos(u), std::sin(v), std::cos(v) * std::sin(u));
      const glm::dvec3 p = glm::dvec3((Torus::R + Torus::r * std::cos(v)) * std::cos(u), Torus::r * std::sin(v),
                                      (Torus::R + Torus::r * std::cos(v)) * std::sin(u));
      for (Precision precision : {Precision::double_, Precision::single}) {
        // Off the surface by more than the rounding of f at p in the precision searched.
        const RayQuery q = torus.ray(p + (precision == Precision::single ? 1e-5 : 1e-9) * n, n, 1.0);
        EvalStats shadow, camera;
        EXPECT_FALSE(lipschitz(Torus::bound, 1e-5, precision).any_root(q, shadow));
        EXPECT_FALSE(lipschitz(Torus::bound, 1e-5, precision).first_root(q, camera));
        EXPECT_EQ(shadow.unresolved, 0u) << "u " << u << ", v " << v << ", " << to_string(precision);
        EXPECT_EQ(camera.unresolved, 0u) << "u " << u << ", v " << v << ", " << to_string(precision);
        ++rays;
      }
    }
  EXPECT_EQ(rays, 60);
}

TEST(LipschitzBisect, RayTangentToTheTorusIsUnresolved) {
  // Along y = r, z = 0 the torus is g = (x² − 1)²: double roots at x = ±1, touched, not crossed.
  // A real contact still counts, also when the ray starts just before it.
  const Torus torus;
  for (double start : {-1.5, -1.001}) {
    EvalStats stats;
    EXPECT_FALSE(lipschitz(Torus::bound, 1e-4).first_root(torus.ray({start, 0.5, 0}, {1, 0, 0}, 3), stats));
    EXPECT_EQ(stats.unresolved, 1u) << start;
    EXPECT_EQ(stats.budget_exhausted, 0u) << start;
  }
  // Below the top of the tube, at y = 0.4, the ray crosses the tube's section
  // (|x| − 1)² + y² = r² first at x = −1.3: nothing unresolved on the way.
  EvalStats stats;
  const auto hit = lipschitz(Torus::bound, 1e-9).first_root(torus.ray({-1.5, 0.4, 0}, {1, 0, 0}, 3), stats);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(-1.5 + hit->t, -1.3, 1e-8);
  EXPECT_EQ(stats.unresolved, 0u);
}

TEST(LipschitzBisect, EstimatedBoundIsTheOneCheckedAndShown) {
  // max_gradient = 0 (the default): create estimates 1.5 × the largest |∇f| on a 17³ grid over
  // the bounds, here at the corners (1.5, 0.5, 1.5): ∇f = (22·1.5 − 12, 22·0.5, 22·1.5 − 12),
  // |∇f| = √1003. The value is recorded where labels and the render check read it, so a slope
  // below it does not warn "max_gradient is 0: the surface may have holes".
  const Torus torus;
  const StrategyInfo* info = find_strategy("lipschitz-bisect");
  ASSERT_NE(info, nullptr);
  std::vector<std::string> warnings;
  StrategyOptions chosen;
  StrategyContext context;
  context.bounds_diagonal = std::sqrt(19.0);
  context.box_lo = {-1.5, -0.5, -1.5};
  context.box_hi = {1.5, 0.5, 1.5};
  context.field = &torus.tape;
  context.warnings = &warnings;
  context.chosen = &chosen;
  StrategyOptions options = info->resolve({}, context);
  EXPECT_EQ(options.at("max_gradient"), 0);
  ASSERT_TRUE(info->create(options, context));
  ASSERT_EQ(chosen.count("max_gradient"), 1u);
  EXPECT_NEAR(chosen.at("max_gradient"), 1.5 * std::sqrt(1003.0), 1e-9);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("estimated 47.5"), std::string::npos) << warnings[0];
  options["max_gradient"] = chosen.at("max_gradient");
  EvalStats stats;
  stats.max_slope = std::sqrt(1003.0);  // the largest slope a ray can see in the box
  EXPECT_TRUE(info->check_render(options, stats).empty());
  stats.max_slope = 50;
  ASSERT_EQ(info->check_render(options, stats).size(), 1u);
  EXPECT_NE(info->check_render(options, stats)[0].find("but max_gradient is 47.5"), std::string::npos);
}

}  // namespace
}  // namespace zs
