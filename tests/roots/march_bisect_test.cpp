// march-bisect against univariate functions with known roots, and its work counts against what
// its step and tolerance imply.
#include <cmath>

#include <gtest/gtest.h>

#include "roots/march.h"
#include "univariate.h"

namespace zs {
namespace {

using testing_support::Univariate;

MarchBisect finder(double step, double tolerance, long max_steps = 100000) {
  return MarchBisect(MarchBisectOptions{step, tolerance, max_steps});
}

/// march-bisect's bisection cuts a bracket of width h into 9 parts a pass (8 points in the
/// lanes, roots/ray_batch.h) until it is at most tol wide.
uint64_t passes(double h, double tol) {
  return static_cast<uint64_t>(std::ceil(std::log(h / tol) / std::log(9.0)));
}

TEST(MarchBisect, FindsSqrtTwoWithCountsFromStep) {
  Univariate g("x^2 - 2", 0, 3);
  EvalStats stats;
  auto root = finder(0.25, 1e-10).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, std::sqrt(2.0), 1e-10);
  EXPECT_LE(root->t, std::sqrt(2.0));  // the near end of the bracket
  EXPECT_LE(root->t_err, 1e-10);
  // √2 ≈ 1.414 lies in the 6th step [1.25, 1.5]: 1 + 6 samples, then the passes, each
  // counting the points up to the first sign change (1 … 8).
  EXPECT_EQ(stats.steps, 6u);
  EXPECT_GE(stats.refine_iterations, passes(0.25, 1e-10));
  EXPECT_LE(stats.refine_iterations, 8 * passes(0.25, 1e-10));
  EXPECT_EQ(stats.evals, 1 + 6 + stats.refine_iterations);
  EXPECT_EQ(stats.brackets, 1u);
}

TEST(MarchBisect, FirstOfSeveralRoots) {
  Univariate g("(x - 1.1) * (x - 2.2) * (x - 3.3)", 0, 4);
  EvalStats stats;
  auto root = finder(0.3, 1e-12).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, 1.1, 1e-11);
}

TEST(MarchBisect, CosineFirstRootIsHalfPi) {
  Univariate g("cos(x)", 0, 10);
  EvalStats stats;
  auto root = finder(0.1, 1e-12).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, M_PI / 2, 1e-11);
}

TEST(MarchBisect, RootInsideSpanWithOffsetStart) {
  Univariate g("exp(x) - 5", 1, 2);
  EvalStats stats;
  auto root = finder(0.01, 1e-12).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, std::log(5.0), 1e-11);
}

TEST(MarchBisect, NoRootMeansNoHitAndFullMarch) {
  Univariate g("x^2 + 1", 0, 1);
  EvalStats stats;
  EXPECT_FALSE(finder(0.125, 1e-9).first_root(g.query, stats));
  EXPECT_EQ(stats.evals, 9u);  // t = 0, 0.125, ..., 1
  EXPECT_EQ(stats.steps, 8u);
}

TEST(MarchBisect, TwoRootsWithinOneStepAreMissedByDesign) {
  // No sign change between samples 1.0 and 1.2: the documented blind spot of marching.
  Univariate g("(x - 1.01) * (x - 1.05)", 0, 2);
  EvalStats stats;
  EXPECT_FALSE(finder(0.2, 1e-9).first_root(g.query, stats));
  // A step smaller than the gap finds the first one.
  auto root = finder(0.01, 1e-12).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, 1.01, 1e-11);
}

TEST(MarchBisect, TangentRootHasNoSignChange) {
  Univariate g("(x - 0.77)^2", 0, 2);
  EvalStats stats;
  EXPECT_FALSE(finder(0.1, 1e-9).first_root(g.query, stats));
}

TEST(MarchBisect, ExactZeroAtASampleIsARoot) {
  Univariate g("x - 0.5", 0, 1);
  EvalStats stats;
  auto root = finder(0.25, 1e-9).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_EQ(root->t, 0.5);
  EXPECT_EQ(root->t_err, 0);
}

TEST(MarchBisect, AnyRootStopsAtTheBracket) {
  Univariate g("x - 0.33", 0, 1);
  EvalStats stats;
  EXPECT_TRUE(finder(0.1, 1e-12).any_root(g.query, stats));
  EXPECT_EQ(stats.refine_iterations, 0u);
  EXPECT_EQ(stats.evals, 5u);  // 0, 0.1, 0.2, 0.3, 0.4
  Univariate none("x + 1", 0, 1);
  EXPECT_FALSE(finder(0.1, 1e-12).any_root(none.query, stats));
}

TEST(MarchBisect, MaxStepsWidensTheStepAndCountsTheRay) {
  Univariate g("x - 0.999", 0, 1);
  EvalStats stats;
  auto root = finder(1e-4, 1e-9, 100).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, 0.999, 1e-9);
  EXPECT_EQ(stats.budget_exhausted, 1u);
  EXPECT_EQ(stats.steps, 100u);  // the bracket [0.99, 1.0] is the 100th step
}

TEST(MarchBisect, NaNSamplesAreSkippedAndCounted) {
  // sqrt(x - 0.5) is NaN for x < 0.5; the root of sqrt(x - 0.5) - 0.5 is x = 0.75.
  Univariate g("sqrt(x - 0.5) - 0.5", 0, 1);
  EvalStats stats;
  auto root = finder(0.1, 1e-12).first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, 0.75, 1e-11);
  // t = 0, 0.1, 0.2, 0.3, 0.4, and the search for the domain's edge between 0.4 and 0.5 (a root
  // could lie between the edge and the first finite sample).
  EXPECT_GT(stats.nonfinite, 5u);
}

TEST(StrategyRegistry, MarchBisectIsRegisteredWithScaledDefaults) {
  const StrategyInfo* info = find_strategy("march-bisect");
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(find_strategy("no-such-thing"), nullptr);
  const StrategyOptions options = info->resolve({{"tolerance", 1e-6}}, StrategyContext{5.12});
  EXPECT_DOUBLE_EQ(options.at("step"), 5.12 / 512);
  EXPECT_DOUBLE_EQ(options.at("tolerance"), 1e-6);
  EXPECT_DOUBLE_EQ(options.at("max_steps"), 100000);
  auto created = info->create(options, StrategyContext{5.12});
  ASSERT_NE(created, nullptr);
  Univariate g("x - 0.3", 0, 1);
  EvalStats stats;
  auto root = created->first_root(g.query, stats);
  ASSERT_TRUE(root);
  EXPECT_NEAR(root->t, 0.3, 1e-6);
}

}  // namespace
}  // namespace zs
