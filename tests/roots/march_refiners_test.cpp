// The uniform march with each refiner (march-bisect, -illinois, -toms748, -newton) in float and
// double: the same march finds the same brackets, so every refiner must agree on where roots
// are and are not; only the refinement work differs.
#include <cmath>
#include <tuple>

#include <gtest/gtest.h>

#include "roots/march.h"
#include "univariate.h"

namespace zs {
namespace {

using testing_support::Univariate;

class MarchRefiners : public ::testing::TestWithParam<std::tuple<BracketRefiner, Precision>> {
 protected:
  BracketRefiner refiner() const { return std::get<0>(GetParam()); }
  Precision precision() const { return std::get<1>(GetParam()); }
  bool single() const { return precision() == Precision::single; }
  /// The accuracy to expect: float resolves t ≈ 1..4 to a few 1e-7.
  double accuracy(double tolerance) const { return single() ? 1e-6 : tolerance; }

  UniformMarch finder(double step, double tolerance, long max_iterations = 100) const {
    MarchOptions o;
    o.step = step;
    o.tolerance = tolerance;
    o.refiner = refiner();
    o.max_iterations = max_iterations;
    o.precision = precision();
    return UniformMarch(o);
  }
};

TEST_P(MarchRefiners, SqrtTwoToTheToleranceFromTheNearSide) {
  Univariate g("x^2 - 2", 0, 3);
  EvalStats stats;
  auto root = finder(0.25, 1e-10).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, std::sqrt(2.0), accuracy(1e-10));
  EXPECT_LE(root->t, std::sqrt(2.0) + (single() ? 2e-7 : 0));  // near end (float rounds sqrt2)
  EXPECT_LE(root->t_err, accuracy(1e-10));
  EXPECT_GE(root->t + root->t_err, std::sqrt(2.0) - (single() ? 2e-7 : 0));
  // √2 lies in the 6th step [1.25, 1.5]: 1 + 6 samples, then the refinement.
  EXPECT_EQ(stats.steps, 6u);
  EXPECT_EQ(stats.brackets, 1u);
  EXPECT_EQ(stats.evals, 7 + stats.refine_iterations);
  EXPECT_EQ(stats.budget_exhausted, 0u);
}

TEST_P(MarchRefiners, RefinementWorkMatchesTheMethod) {
  // Same bracket [1.25, 1.5], tolerance 1e-10. Bisection cuts it into 9 parts a pass (8 points
  // in the lanes) and counts the points up to the first past √2: the count below follows from
  // that definition (in float it stops at 2 ulp ≈ 3.6e-7, after at most 7 passes). The others
  // converge superlinearly (Newton 2, TOMS 748 ≈ 1.65, Illinois ≈ 1.44 per evaluation) from a
  // start already ~2 digits good, to the counts derived in refine_test.cpp
  // (Refine.FastRefinersNeedFarFewerEvaluationsThanBisection): 4, 5 and 6 — plain regula falsi
  // would take 8, so the Illinois halving must act.
  Univariate g("x^2 - 2", 0, 3);
  EvalStats stats;
  ASSERT_TRUE(finder(0.25, 1e-10).first_root(g.query, stats));
  switch (refiner()) {
    case BracketRefiner::bisection:
      if (single()) {
        EXPECT_GE(stats.refine_iterations, 7u);
        EXPECT_LE(stats.refine_iterations, 56u);
      } else {
        uint64_t points = 0;
        for (double a = 1.25, b = 1.5; b - a > 1e-10;) {
          const double h = (b - a) / 9;
          int below = 0;  // points left of √2: the pass reads them and the first one past it
          while (below < 8 && a + (below + 1) * h < std::sqrt(2.0)) ++below;
          points += static_cast<uint64_t>(std::min(below + 1, 8));
          const double next_a = a + below * h;
          b = below < 8 ? a + (below + 1) * h : b;
          a = next_a;
        }
        EXPECT_EQ(stats.refine_iterations, points);
      }
      break;
    case BracketRefiner::newton: EXPECT_LE(stats.refine_iterations, 4u); break;
    case BracketRefiner::toms748: EXPECT_LE(stats.refine_iterations, 5u); break;
    case BracketRefiner::illinois: EXPECT_LE(stats.refine_iterations, 6u); break;
  }
}

TEST_P(MarchRefiners, FirstOfSeveralRoots) {
  Univariate g("(x - 1.1) * (x - 2.2) * (x - 3.3)", 0, 4);
  EvalStats stats;
  auto root = finder(0.3, 1e-12).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, 1.1, accuracy(1e-11));
  Univariate c("cos(x)", 0, 10);
  root = finder(0.1, 1e-12).first_root(c.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, M_PI / 2, accuracy(1e-11));
}

TEST_P(MarchRefiners, NoRootIsAFullMarch) {
  Univariate g("x^2 + 1", 0, 1);
  EvalStats stats;
  EXPECT_FALSE(finder(0.125, 1e-9).first_root(g.query, stats));
  EXPECT_EQ(stats.evals, 9u);
  EXPECT_EQ(stats.refine_iterations, 0u);
}

TEST_P(MarchRefiners, RootJustPastT1IsNone) {
  Univariate g("x - 1.001", 0, 1);
  EvalStats stats;
  EXPECT_FALSE(finder(0.1, 1e-9).first_root(g.query, stats));
  EXPECT_FALSE(finder(0.1, 1e-9).any_root(g.query, stats));
}

TEST_P(MarchRefiners, TangentRootIsMissed) {
  // (x − 0.77)² never changes sign: no bracket, so no refiner ever sees it.
  Univariate g("(x - 0.77)^2", 0, 2);
  EvalStats stats;
  EXPECT_FALSE(finder(0.1, 1e-9).first_root(g.query, stats));
  EXPECT_EQ(stats.brackets, 0u);
}

TEST_P(MarchRefiners, NaNRegionIsSkipped) {
  // NaN for x < 0.5; the root of sqrt(x − 0.5) − 0.5 is 0.75.
  Univariate g("sqrt(x - 0.5) - 0.5", 0, 1);
  EvalStats stats;
  auto root = finder(0.1, 1e-12).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, 0.75, accuracy(1e-11));
  // t = 0, 0.1, 0.2, 0.3, 0.4, and the search for the domain's edge between 0.4 and 0.5.
  EXPECT_GT(stats.nonfinite, 5u);
}

TEST_P(MarchRefiners, RootJustInsideTheDomainIsFound) {
  // NaN for x < 0.45, root at 0.4501: between the domain's edge and the first finite sample,
  // 0.5, where g is already positive — no two samples bracket it. Found by locating the edge
  // (stress case log-negative: every march missed such roots).
  Univariate g("sqrt(x - 0.45) - 0.01", 0, 1);
  EvalStats stats;
  auto root = finder(0.1, 1e-12).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, 0.4501, accuracy(1e-9));
}

TEST_P(MarchRefiners, SignChangeAcrossNaNIsNoHitAndTheMarchGoesOn) {
  // Negative below 0.9, NaN on (0.9, 1.1), positive above; the real root is at 3.
  Univariate g("(x - 1) / sqrt((x - 1)^2 - 0.01) * (3 - x)", 0, 4);
  EvalStats stats;
  auto root = finder(0.25, 1e-12).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, 3, accuracy(1e-11));
  EXPECT_EQ(stats.brackets, 2u);
  EvalStats shadow;
  Univariate only_gap("(x - 1) / sqrt((x - 1)^2 - 0.01)", 0, 2);
  EXPECT_FALSE(finder(0.25, 1e-12).first_root(only_gap.query, shadow));
  EXPECT_FALSE(finder(0.25, 1e-12).any_root(only_gap.query, shadow));
}

TEST_P(MarchRefiners, AnyRootAgreesWithFirstRoot) {
  const char* fields[] = {"x^2 - 2",     "x^2 + 1",          "(x - 0.77)^2", "cos(3*x)",
                          "x - 1.001",   "sqrt(x - 0.5) - 0.5", "exp(x) - 5",
                          "(x - 1) / sqrt((x - 1)^2 - 0.01)"};
  for (const char* f : fields) {
    Univariate g(f, 0, 1);
    EvalStats a, b;
    EXPECT_EQ(finder(0.05, 1e-9).first_root(g.query, a).has_value(),
              finder(0.05, 1e-9).any_root(g.query, b))
        << f;
    EXPECT_EQ(b.refine_iterations, 0u) << f;  // no NaN inside a bracket here: no refinement
  }
}

TEST_P(MarchRefiners, ExactZeroAtASample) {
  Univariate g("x - 0.5", 0, 1);
  EvalStats stats;
  auto root = finder(0.25, 1e-9).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_EQ(root->t, 0.5);
  EXPECT_EQ(root->t_err, 0);
}

INSTANTIATE_TEST_SUITE_P(
    AllRefiners, MarchRefiners,
    ::testing::Combine(::testing::Values(BracketRefiner::bisection, BracketRefiner::illinois,
                                         BracketRefiner::toms748, BracketRefiner::newton),
                       ::testing::Values(Precision::double_, Precision::single)),
    [](const auto& param_info) {
      std::string name = to_string(std::get<0>(param_info.param));
      return name + "_" + to_string(std::get<1>(param_info.param));
    });

TEST(MarchRegistry, AllFourRefinersAreRegisteredWithTheirOptions) {
  for (const char* name : {"march-bisect", "march-illinois", "march-toms748", "march-newton"}) {
    const StrategyInfo* info = find_strategy(name);
    ASSERT_NE(info, nullptr) << name;
    EXPECT_NE(info->find_option("step"), nullptr) << name;
    EXPECT_EQ(info->find_option("max_iterations") != nullptr,
              std::string(name) != "march-bisect")
        << name;
    StrategyContext context{2.0};
    context.precision = Precision::single;
    const StrategyOptions options = info->resolve({}, context);
    EXPECT_DOUBLE_EQ(options.at("step"), 2.0 / 512) << name;
    auto created = info->create(options, context);
    Univariate g("x - 0.3", 0, 1);
    EvalStats stats;
    auto root = created->first_root(g.query, stats);
    ASSERT_TRUE(root) << name;
    EXPECT_NEAR(root->t, 0.3, 1e-6) << name;
  }
}

TEST(MarchRegistry, FloatPrecisionReallyComputesInFloat) {
  // 1 + 1e-9 is 1 in float: g = (x − 1) − 1e-9·x has its root at 1/(1 − 1e-9) ≈ 1 + 1e-9 in
  // double, but in float every sample near 1 rounds the 1e-9 term away.
  Univariate g("(x - 1) - 1e-9*x", 0, 2);
  MarchOptions o;
  o.step = 0.1;
  o.tolerance = 1e-15;
  EvalStats stats;
  auto d = UniformMarch(o).first_root(g.query, stats);
  o.precision = Precision::single;
  auto f = UniformMarch(o).first_root(g.query, stats);
  ASSERT_TRUE(d && f);
  EXPECT_NEAR(d->t, 1 + 1e-9, 1e-14);
  EXPECT_GT(f->t_err, 1e-8);  // float cannot narrow a bracket at 1 below ~1e-7
}

}  // namespace
}  // namespace zs
