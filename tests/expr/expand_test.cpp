// expand_polynomial against the tape it expands: the monomials summed at random points give f
// there (an independent evaluation path), and non-polynomials expand to nothing.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "expr/expand.h"

namespace zs::expr {
namespace {

double sum_of(const std::vector<Monomial>& terms, double x, double y, double z, double& magnitude) {
  double s = 0;
  magnitude = 0;
  for (const Monomial& m : terms) {
    const double v = m.c * std::pow(x, m.i) * std::pow(y, m.j) * std::pow(z, m.k);
    s += v;
    magnitude += std::abs(v);
  }
  return s;
}

TEST(ExpandPolynomial, MonomialsReproduceTheTape) {
  const char* equations[] = {
      "x^2 + y^2 + z^2 - 1",
      "(x^2 + y^2 + z^2 + 0.8)^2 - 4*(x^2 + z^2)",
      "(x^2 + y^2 + z^2 - 1.69)^2 - 1.3*(1 - z - sqrt(2)*x)*(1 - z + sqrt(2)*x)*(1 + z + sqrt(2)*y)*(1 + z - sqrt(2)*y)",
      "4*(2.618*x^2 - y^2)*(2.618*y^2 - z^2)*(2.618*z^2 - x^2) - 4.236*(x^2 + y^2 + z^2 - 1)^2",
      "(2*x - 1)^3 / 4 - x*y*z + 0.5",
  };
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> coord(-1.5, 1.5);
  for (const char* e : equations) {
    const Tape f = compile(e, SourceLoc{"test", 1, 1});
    const auto terms = expand_polynomial(f);
    ASSERT_TRUE(terms) << e;
    int top = 0;
    for (const Monomial& m : *terms) top = std::max(top, m.i + m.j + m.k);
    EXPECT_EQ(top, f.degree()) << e;
    for (int n = 0; n < 200; ++n) {
      const double x = coord(random), y = coord(random), z = coord(random);
      double magnitude = 0;
      const double s = sum_of(*terms, x, y, z, magnitude);
      EXPECT_NEAR(s, f.eval<double>(x, y, z), 1e-12 * (magnitude + 1)) << e;
    }
  }
}

TEST(ExpandPolynomial, KnownCoefficients) {
  const auto terms = expand_polynomial(compile("(x + 2*y)^2 - 3*z", SourceLoc{"test", 1, 1}));
  ASSERT_TRUE(terms);
  // x² + 4xy + 4y² − 3z, by descending degree then (i, j, k) descending.
  ASSERT_EQ(terms->size(), 4u);
  EXPECT_EQ((*terms)[0].i, 2);
  EXPECT_DOUBLE_EQ((*terms)[0].c, 1);
  EXPECT_EQ((*terms)[1].i, 1);
  EXPECT_EQ((*terms)[1].j, 1);
  EXPECT_DOUBLE_EQ((*terms)[1].c, 4);
  EXPECT_EQ((*terms)[2].j, 2);
  EXPECT_DOUBLE_EQ((*terms)[2].c, 4);
  EXPECT_EQ((*terms)[3].k, 1);
  EXPECT_DOUBLE_EQ((*terms)[3].c, -3);
}

TEST(ExpandPolynomial, NonPolynomialsGiveNothing) {
  EXPECT_FALSE(expand_polynomial(compile("sqrt(x^2 + y^2) - 1 + z", SourceLoc{"test", 1, 1})));
  EXPECT_FALSE(expand_polynomial(compile("sin(x) - y", SourceLoc{"test", 1, 1})));
}

}  // namespace
}  // namespace zs::expr
