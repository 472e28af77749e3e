// The certificates of roots/exclusion on polynomials with known roots: they never claim "no
// root" where there is one, nor a sign change where there is none, and decide the clear cases.
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "known_roots.h"
#include "roots/exclusion.h"
#include "roots/polynomial.h"

namespace zs {
namespace {

/// scale·Π (s − r) as a RayPolynomial on [0, 1].
RayPolynomial from_roots(const std::vector<double>& roots, double scale = 1) {
  return testing_support::from_roots(roots, {}, scale);
}

TEST(Exclusion, NoRootOnlyWhereThereIsNone) {
  EXPECT_TRUE(certainly_no_root(from_roots({-1, 2})));
  EXPECT_TRUE(certainly_no_root(from_roots({1.5, 1.7, -0.2, -3}, -2)));
  EXPECT_FALSE(certainly_no_root(from_roots({0.5, 2})));
  EXPECT_FALSE(certainly_no_root(from_roots({0.3, 0.3, 4})));  // a double (tangent) root
  EXPECT_FALSE(certainly_no_root(from_roots({0, 2})));         // a root at the end
  // (s − ½)² + δ²: no real root, but so close to one that the certificate leaves it to Sturm.
  RayPolynomial near = from_roots({0.5, 0.5});
  near.c[0] += 1e-9;
  EXPECT_FALSE(certainly_no_root(near));
  near.c[0] += 0.5;  // s² − s + 0.75: Bernstein coefficients 0.75, 0.25, 0.75
  EXPECT_TRUE(certainly_no_root(near));

  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> inside(0, 1), outside(1.01, 3);
  for (int n = 0; n < 2000; ++n) {
    std::vector<double> roots;
    const int degree = 1 + static_cast<int>(random() % 8);
    for (int k = 0; k < degree; ++k) roots.push_back(random() % 2 ? outside(random) : -outside(random) + 1);
    const bool any_inside = random() % 2 == 0;
    if (any_inside) roots[0] = inside(random);
    const RayPolynomial p = from_roots(roots, random() % 2 ? 1 : -3);
    if (any_inside) {
      EXPECT_FALSE(certainly_no_root(p)) << "degree " << degree;
    }
  }
}

// A shadow ray leaves the surface it starts on: P(0) is tiny. b_0 = P(0) exactly, so only its
// sign matters — a root just behind the start leaves [0, 1] empty, one just after it is a root.
TEST(Exclusion, ARayStartingOnTheSurfaceIsDecided) {
  for (double delta : {1e-9, 1e-13, 1e-300}) {
    const RayPolynomial behind = from_roots({-delta, 1.5, 2.5, -0.7}, -1);
    EXPECT_EQ(certain_bernstein_variations(behind), 0) << delta;
    EXPECT_TRUE(certainly_no_root(behind)) << delta;
    const RayPolynomial ahead = from_roots({delta, 1.5, 2.5, -0.7}, -1);
    EXPECT_EQ(certain_bernstein_variations(ahead), 1) << delta;
    EXPECT_FALSE(certainly_no_root(ahead)) << delta;
    // A second root inside: the tiny P(0) does not hide it.
    const RayPolynomial through = from_roots({-delta, 0.6, 2.5, -0.7, 1.9, -3, 4, 5});
    EXPECT_FALSE(certainly_no_root(through)) << delta;
  }
}

TEST(Exclusion, SignChangeOnlyWhereThereIsOne) {
  EXPECT_TRUE(certain_sign_change(from_roots({0.4})));
  EXPECT_TRUE(certain_sign_change(from_roots({0.2, 0.5, 0.9}, -1)));
  EXPECT_FALSE(certain_sign_change(from_roots({0.2, 0.5})));  // two roots: no end sign change
  EXPECT_FALSE(certain_sign_change(from_roots({0, 0.5})));    // P(0) = 0 is not "beyond rounding"
  EXPECT_FALSE(certain_sign_change(from_roots({2})));
}

// A shadow ray's sign change inside (0, 1) (sturm's interior_sign_change), coarsest dyadic
// point first: found at the first sample between two roots, never where none lies between.
TEST(Exclusion, InteriorSignChangeAtTheFirstSampleBetweenTwoRoots) {
  // Roots 0.3 and 0.4: P < 0 only on (0.3, 0.4); the samples ½, ¼, ¾, ⅛ fall outside, ⅜ inside.
  InteriorSignChange in = interior_sign_change(from_roots({0.3, 0.4}));
  EXPECT_TRUE(in.found);
  EXPECT_EQ(in.tried, 5);
  // Roots 0.55 and 0.6 hold no sixteenth between them (9/16 = 0.5625 does): found at the 12th
  // sample, 9/16, the last level's second (1/2, 1/4, 3/4, 1/8 … 7/8, 1/16, 3/16, 5/16, 7/16, 9/16).
  in = interior_sign_change(from_roots({0.55, 0.6}, -3));
  EXPECT_TRUE(in.found);
  EXPECT_EQ(in.tried, 12);
  // Roots 0.3 and 0.31: no sample between (5/16 = 0.3125), so all fifteen fail.
  in = interior_sign_change(from_roots({0.3, 0.31}));
  EXPECT_FALSE(in.found);
  EXPECT_EQ(in.tried, interior_sample_count);
  // One root: the samples past it have the other sign (the end certificate's case as well).
  EXPECT_TRUE(interior_sign_change(from_roots({0.7})).found);
  // No root in (0, 1), or a double one: never a sign change.
  EXPECT_FALSE(interior_sign_change(from_roots({-0.5, 1.5})).found);
  EXPECT_FALSE(interior_sign_change(from_roots({0.5, 0.5})).found);
  // P(0) = 0 is within its rounding: nothing is tried.
  EXPECT_EQ(interior_sign_change(from_roots({0, 0.5})).tried, 0);
}

}  // namespace
}  // namespace zs
