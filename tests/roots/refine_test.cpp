// The bracket refiners on brackets with known roots: each ends with a bracket around the root no
// wider than the tolerance, the fast ones in far fewer evaluations than bisection, and none turns
// a sign change across a NaN gap into a hit.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "roots/refine.h"

namespace zs {
namespace {

/// g(t) = f(t, 0, 0).
struct Line {
  expr::Tape tape;
  RayQuery query;
  explicit Line(const std::string& f) : tape(expr::compile(f, SourceLoc{"test", 1, 1})) {
    query.field = &tape;
    query.direction = {1, 0, 0};
  }
};

template <class T>
std::optional<Bracket<T>> run(BracketRefiner kind, const std::string& f, T a, T b, double tol,
                              EvalStats& stats, long max_iterations = 100) {
  Line line(f);
  const RayFunction<T> g(line.query, stats);
  return refine(kind, g, Bracket<T>{a, b, g(a), g(b)}, RefineOptions{tol, max_iterations}, stats);
}

constexpr BracketRefiner kAll[] = {BracketRefiner::bisection, BracketRefiner::illinois,
                                   BracketRefiner::toms748, BracketRefiner::newton};

/// Plain regula falsi, written out here as the reference the Illinois rule improves on: the
/// false-position point, no halving, the same stopping rule as refine.h's Illinois (a sample
/// kept tol/2 inside the bracket). Returns the number of evaluations to a bracket ≤ tol wide.
template <class F>
int plain_regula_falsi(F g, double a, double b, double tol) {
  double ga = g(a), gb = g(b);
  int evaluations = 0;
  while (b - a > tol && evaluations < 1000) {
    double c = a + (b - a) * (ga / (ga - gb));
    c = std::clamp(c, a + tol / 2, b - tol / 2);
    const double gc = g(c);
    ++evaluations;
    if (gc == 0) break;
    if ((gc < 0) == (ga < 0)) {
      a = c;
      ga = gc;
    } else {
      b = c;
      gb = gc;
    }
  }
  return evaluations;
}

TEST(Refine, EveryRefinerBracketsSqrtTwoToTheTolerance) {
  for (BracketRefiner kind : kAll) {
    EvalStats stats;
    auto br = run<double>(kind, "x^2 - 2", 1.25, 1.5, 1e-10, stats);
    ASSERT_TRUE(br) << to_string(kind);
    EXPECT_LE(br->a, std::sqrt(2.0)) << to_string(kind);
    EXPECT_GE(br->b, std::sqrt(2.0)) << to_string(kind);
    EXPECT_LE(br->b - br->a, 1e-10) << to_string(kind);
    EXPECT_LT(br->ga, 0) << to_string(kind);  // the near end keeps the sign of g(a)
    EXPECT_EQ(stats.budget_exhausted, 0u) << to_string(kind);
    EXPECT_EQ(stats.fallbacks, 0u) << to_string(kind);
    EXPECT_EQ(stats.evals, 2 + stats.refine_iterations) << to_string(kind);  // + the two ends
  }
}

TEST(Refine, FastRefinersNeedFarFewerEvaluationsThanBisection) {
  // Bisection from a 0.25 bracket to 1e-10 halves ceil(log2(0.25e10)) = 32 times. The others
  // are held to what their order gives from the first false-position point, c0 = 1.4091
  // (error e0 = 5.1e-3), counting c0 and the one sample each needs past the root to close the
  // bracket from the far side (refine.h); the counts are exact, the bounds leave no slack:
  // - Newton, e ↦ e²/(2√2): 5.1e-3 → 9.2e-6 → 3.0e-11, then the closing sample: 4.
  // - TOMS 748 (asymptotic order ≈ 1.65 per evaluation; Alefeld, Potra & Shi 1995): 5.
  // - Illinois (order ≈ 1.44 per evaluation, Dowell & Jarratt 1971): 6. Plain regula falsi on
  //   this convex g keeps b = 1.5 for good and shrinks only from a, linearly (factor ≈ 0.03 per
  //   step), and needs 8 (plain_regula_falsi, checked below): with the halving removed the
  //   Illinois count becomes 8 and this test fails.
  auto iterations = [](BracketRefiner kind) {
    EvalStats stats;
    run<double>(kind, "x^2 - 2", 1.25, 1.5, 1e-10, stats);
    return stats.refine_iterations;
  };
  EXPECT_EQ(iterations(BracketRefiner::bisection), 32u);
  EXPECT_LE(iterations(BracketRefiner::newton), 4u);
  EXPECT_LE(iterations(BracketRefiner::toms748), 5u);
  EXPECT_LE(iterations(BracketRefiner::illinois), 6u);
  EXPECT_EQ(plain_regula_falsi([](double x) { return x * x - 2; }, 1.25, 1.5, 1e-10), 8);
}

TEST(Refine, IllinoisDoesNotStallWherePlainRegulaFalsiDoes) {
  // g = exp(x) − 2 on [0, 4]: convex and steep at b (g(4) ≈ 52.6), so plain regula falsi keeps
  // b for good and gains only a factor ≈ 1 − g′(ln 2)·(4 − ln 2)/g(4) ≈ 0.87 per step: 168
  // steps to 1e-10 (plain_regula_falsi counts them). The Illinois halving of the
  // retained value moves b after two steps on one side and restores superlinear order; every
  // refiner but bisection must close the bracket far inside the budget of 100.
  const double root = std::log(2.0);
  EXPECT_EQ(plain_regula_falsi([](double x) { return std::exp(x) - 2; }, 0.0, 4.0, 1e-10), 168);
  for (BracketRefiner kind : kAll) {
    EvalStats stats;
    auto br = run<double>(kind, "exp(x) - 2", 0.0, 4.0, 1e-10, stats);
    ASSERT_TRUE(br) << to_string(kind);
    EXPECT_LE(br->a, root) << to_string(kind);
    EXPECT_GE(br->b, root) << to_string(kind);
    EXPECT_LE(br->b - br->a, 1e-10) << to_string(kind);
    EXPECT_EQ(stats.budget_exhausted, 0u) << to_string(kind);
    EXPECT_EQ(stats.fallbacks, 0u) << to_string(kind);
  }
  auto iterations = [](BracketRefiner kind) {
    EvalStats stats;
    run<double>(kind, "exp(x) - 2", 0.0, 4.0, 1e-10, stats);
    return stats.refine_iterations;
  };
  // Bisection: ceil(log2(4e10)) = 36. The others start from c0 = 0.0746 (error 0.62, the
  // secant of a steep convex g is poor): Newton's quadratic steps need 7 with the closing
  // sample, TOMS 748 8, Illinois 11 (its first steps are regula falsi's until the halving
  // pulls b in) — all far from plain regula falsi's 168 and the budget of 100.
  EXPECT_EQ(iterations(BracketRefiner::bisection), 36u);
  EXPECT_LE(iterations(BracketRefiner::illinois), 11u);
  EXPECT_LE(iterations(BracketRefiner::toms748), 8u);
  EXPECT_LE(iterations(BracketRefiner::newton), 7u);
}

TEST(Refine, FloatRefinementStopsAtTheResolutionOfFloat) {
  // A tolerance far below float's resolution at 1.41 (2 ulp ≈ 2.4e-7) stops there instead.
  for (BracketRefiner kind : kAll) {
    EvalStats stats;
    auto br = run<float>(kind, "x^2 - 2", 1.25f, 1.5f, 1e-12, stats);
    ASSERT_TRUE(br) << to_string(kind);
    EXPECT_NEAR(br->a, std::sqrt(2.0), 1e-6) << to_string(kind);
    EXPECT_LE(br->b - br->a, 4e-7) << to_string(kind);
    EXPECT_LE(stats.refine_iterations, 30u) << to_string(kind);  // bisection: log2(0.25/2.4e-7)
  }
}

TEST(Refine, ExactZeroIsAZeroWidthBracket) {
  EvalStats stats;
  auto br = run<double>(BracketRefiner::bisection, "x - 0.5", 0.0, 1.0, 1e-12, stats);
  ASSERT_TRUE(br);
  EXPECT_EQ(br->a, 0.5);
  EXPECT_EQ(br->b, 0.5);
  EXPECT_EQ(to_root(*br).t_err, 0);
  EXPECT_EQ(stats.refine_iterations, 1u);
  // Illinois's first false-position point of a linear function is its root.
  EvalStats linear;
  br = run<double>(BracketRefiner::illinois, "2*x - 0.75", 0.0, 1.0, 1e-12, linear);
  ASSERT_TRUE(br);
  EXPECT_EQ(to_root(*br).t, 0.375);
  EXPECT_EQ(linear.refine_iterations, 1u);
}

TEST(Refine, SignChangeAcrossANaNGapIsNoRoot) {
  // Negative below 0.9, undefined on (0.9, 1.1), positive above: a sign change, but no root.
  const std::string f = "(x - 1) / sqrt((x - 1)^2 - 0.01)";
  for (BracketRefiner kind : kAll) {
    EvalStats stats;
    EXPECT_FALSE(run<double>(kind, f, 0.8, 1.2, 1e-12, stats)) << to_string(kind);
    EXPECT_GT(stats.nonfinite, 0u) << to_string(kind);
    if (kind != BracketRefiner::bisection) {
      EXPECT_EQ(stats.fallbacks, 1u) << to_string(kind);
    }
  }
}

TEST(Refine, UsedUpBudgetReturnsTheBracketAndCountsTheRay) {
  for (BracketRefiner kind : {BracketRefiner::illinois, BracketRefiner::toms748,
                              BracketRefiner::newton}) {
    EvalStats stats;
    auto br = run<double>(kind, "x^2 - 2", 1.0, 2.0, 1e-14, stats, 2);
    ASSERT_TRUE(br) << to_string(kind);
    EXPECT_LE(br->a, std::sqrt(2.0)) << to_string(kind);
    EXPECT_GE(br->b, std::sqrt(2.0)) << to_string(kind);
    EXPECT_EQ(stats.refine_iterations, 2u) << to_string(kind);
    EXPECT_EQ(stats.budget_exhausted, 1u) << to_string(kind);
  }
}

TEST(Refine, NewtonFallsBackToBisectionWhereNewtonDiverges) {
  // atan is flat far from its root: from the secant point 2.27 the Newton step lands at −3.1,
  // and from there it would leave the bracket [−5, 10].
  EvalStats stats;
  auto br = run<double>(BracketRefiner::newton, "atan(x - 0.3)", -5.0, 10.0, 1e-12, stats);
  ASSERT_TRUE(br);
  EXPECT_LE(br->a, 0.3);
  EXPECT_GE(br->b, 0.3);
  EXPECT_LE(br->b - br->a, 1e-12);
  EXPECT_EQ(stats.fallbacks, 1u);
  EXPECT_LT(stats.refine_iterations, 44u);  // bisection alone: ceil(log2(15e12)) = 44
}

TEST(Refine, InfiniteEndsAreBisected) {
  // g(0) = −inf carries a sign; interpolation cannot use it.
  EvalStats stats;
  auto br = run<double>(BracketRefiner::illinois, "log(x) + 1", 0.0, 1.0, 1e-12, stats);
  ASSERT_TRUE(br);
  EXPECT_NEAR(br->a, std::exp(-1.0), 1e-12);
  EXPECT_EQ(stats.fallbacks, 1u);
}

}  // namespace
}  // namespace zs
