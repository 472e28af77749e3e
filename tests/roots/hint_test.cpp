// The neighbouring pixel's root as a hint to the Sturm strategy (RayPolynomial::hint): whatever
// the hint — exact, a little off, at the second root, past a nearer root, at a tangent pair —
// the first root comes back, within the tolerance of the root the polynomial was built from;
// and a good hint really is taken (the sequence's bisection is skipped).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "known_roots.h"
#include "roots/polynomial.h"
#include "roots/root_finder.h"

namespace zs {
namespace {

using testing_support::from_roots;

struct Sturm {
  std::unique_ptr<RootFinder> finder;
  Sturm() {
    const StrategyInfo* info = find_strategy("sturm");
    finder = info->create(info->resolve({{"tolerance", 1e-12}}, StrategyContext{}), StrategyContext{});
  }
  std::optional<Root> first(RayPolynomial p, double hint, EvalStats& stats) const {
    p.hint = hint;
    RayQuery q;
    q.t0 = 0;
    q.t1 = 1;
    q.polynomial = &p;
    return finder->first_root(q, stats);
  }
};

constexpr double none = std::numeric_limits<double>::quiet_NaN();

TEST(SturmHint, FirstRootWhateverTheHint) {
  const Sturm sturm;
  struct Case {
    const char* name;
    RayPolynomial p;
    double first;
  };
  const std::vector<Case> cases = {
      {"quadric", from_roots({0.35, 0.8}, {}), 0.35},
      {"quartic with a complex pair", from_roots({0.42, 0.61}, {{0.5, 0.05}}), 0.42},
      {"second root closer than the reach", from_roots({0.4, 0.4 + 1.0 / 512, 0.9}, {}, -3), 0.4},
      {"octic, clustered", from_roots({0.2, 0.23, 0.57, 0.6, 1.3, -0.4}, {{0.21, 0.01}}), 0.2},
      {"degree 12", from_roots({0.31, 0.33, 0.5, 0.52, 0.7, 0.9, 1.1, 1.3, -0.2, -0.6}, {{0.4, 0.02}}, 2), 0.31},
  };
  for (const Case& c : cases) {
    const std::vector<double> hints = {none,           c.first,         c.first + 1e-4, c.first - 1e-4,
                                       c.first + 3e-3, c.first - 3e-3,  c.first + 0.02, 0.999,
                                       1e-6,           c.first / 2,     0.7,            0.5};
    for (double hint : hints) {
      EvalStats stats;
      const auto r = sturm.first(c.p, hint, stats);
      ASSERT_TRUE(r) << c.name << " hint " << hint;
      EXPECT_NEAR(r->t, c.first, 1e-9) << c.name << " hint " << hint;
    }
  }
}

TEST(SturmHint, NeverTheSecondRoot) {
  // The neighbour's ray hit the far sheet, or the second of two close roots: the hint points
  // at a root that is not the first.
  const Sturm sturm;
  const RayPolynomial p = from_roots({0.2, 0.45, 0.75}, {{0.6, 0.1}});
  for (double hint : {0.45, 0.45 + 1e-4, 0.75, 0.2 + 2e-3}) {
    EvalStats stats;
    const auto r = sturm.first(p, hint, stats);
    ASSERT_TRUE(r) << hint;
    EXPECT_NEAR(r->t, 0.2, 1e-9) << hint;
  }
}

TEST(SturmHint, MissesAndTangentsStayWhatTheCountsSay) {
  const Sturm sturm;
  // No real root in [0, 1] (roots outside, a complex pair over it): a miss whatever the hint.
  const RayPolynomial miss = from_roots({-0.3, 1.4}, {{0.5, 0.01}});
  // A tangent contact: a double root at 0.3 before a simple one.
  const RayPolynomial tangent = from_roots({0.3, 0.3, 0.7}, {});
  for (double hint : {none, 0.3, 0.5, 0.5 + 1e-3}) {
    EvalStats stats;
    EXPECT_FALSE(sturm.first(miss, hint, stats)) << hint;
    const auto r = sturm.first(tangent, hint, stats);
    ASSERT_TRUE(r) << hint;
    EXPECT_NEAR(r->t, 0.3, 1e-5) << hint;
  }
}

TEST(SturmHint, AGoodHintSkipsTheSequence) {
  const Sturm sturm;
  const RayPolynomial p = from_roots({0.42, 0.61}, {{0.5, 0.05}});
  EvalStats without, with;
  const auto a = sturm.first(p, none, without);
  const auto b = sturm.first(p, 0.42 + 2e-4, with);
  ASSERT_TRUE(a && b);
  EXPECT_NEAR(a->t, b->t, 1e-11);
  EXPECT_GT(without.steps, 0u);  // the count bisection ran
  EXPECT_EQ(with.steps, 0u);     // the hint's certificates decided
  EXPECT_LT(with.refine_iterations, without.refine_iterations);
}

}  // namespace
}  // namespace zs
