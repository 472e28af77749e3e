// roots/exclusion's Bernstein form (fixed-degree conversion) and its halving isolation of the
// first root, on polynomials built from known roots: the form reproduces P, and the isolation
// never reports "no root" where there is one, nor a leaf that misses the first root or holds
// a second one.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <complex>
#include <random>
#include <vector>

#include "known_roots.h"
#include "roots/exclusion.h"

namespace zs {
namespace {

using testing_support::from_roots;
using Kind = BernsteinIsolation::Kind;

/// Σ b_i·C(n, i)·s^i·(1 − s)^(n−i): the Bernstein form summed directly (no de Casteljau, no
/// conversion table), to check the form against Horner's P.
double bernstein_sum(const BernsteinForm& f, double s) {
  double sum = 0, binomial = 1;
  for (int i = 0; i <= f.degree; ++i) {
    sum += f.b[static_cast<size_t>(i)] * binomial * std::pow(s, i) * std::pow(1 - s, f.degree - i);
    binomial = binomial * (f.degree - i) / (i + 1);
  }
  return sum;
}

TEST(BernsteinForm, ReproducesThePolynomialAtEveryDegree) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> root(-1.5, 2.5);
  for (int degree = 1; degree <= 12; ++degree)
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> roots(static_cast<size_t>(degree));
      for (double& r : roots) r = root(random);
      const RayPolynomial p = from_roots(roots);
      const BernsteinForm f = bernstein_form(p);
      ASSERT_EQ(f.degree, degree);
      double largest = 0, sum = 0;
      for (int i = 0; i <= degree; ++i) {
        largest = std::max(largest, std::abs(f.b[static_cast<size_t>(i)]));
        sum += std::abs(p.c[static_cast<size_t>(i)]);
      }
      EXPECT_EQ(f.clear, bernstein_clearance(bernstein_clearance_factor(degree), sum));
      EXPECT_EQ(f.b[0], p.c[0]);  // b_0 = P(0), exact
      for (double s : {0.0, 0.13, 0.5, 0.77, 1.0})
        EXPECT_NEAR(bernstein_sum(f, s), p(s), 1e-12 * (1 + largest))
            << "degree " << degree << " s " << s;
      EXPECT_EQ(certain_variations(f), certain_bernstein_variations(p));
    }
}

TEST(BernsteinIsolation, TwoRootsAreSeparatedAndTheFirstIsTaken) {
  // Two simple roots in [0, 1] (two sheets): [0, 1] has two variations; halving separates them.
  const BernsteinIsolation two = certain_first_isolation(from_roots({0.3, 0.7, 2, -1}), 6);
  ASSERT_EQ(two.kind, Kind::one);
  EXPECT_GT(two.halvings, 0);
  EXPECT_LT(two.lo, 0.3);
  EXPECT_GT(two.hi, 0.3);
  EXPECT_LE(two.hi, 0.7);
  // The first root just past a dyadic point, the second close behind.
  const BernsteinIsolation close = certain_first_isolation(from_roots({0.52, 0.6}), 6);
  ASSERT_EQ(close.kind, Kind::one);
  EXPECT_GE(close.lo, 0.5);
  EXPECT_GT(close.hi, 0.52);
  EXPECT_LT(close.hi, 0.6);
}

TEST(BernsteinIsolation, NoRealRootBetweenTwoSheets) {
  // A complex pair over [0, 1]: variations on [0, 1] but no root; halving proves it empty.
  const RayPolynomial pair = from_roots({-0.5, 1.8}, {{0.5, 0.08}});
  EXPECT_NE(certain_bernstein_variations(pair), 0);
  EXPECT_EQ(certain_first_isolation(pair, 6).kind, Kind::none);
  // A pair 1e-5 off the axis at the dyadic 0.5: the halves' coefficients there are ≥ 1e-10,
  // far beyond their rounding (the clearance, ~1e-14 here), so the isolation proves P > 0 at
  // once — a near-tangent that is a miss, as P says.
  EXPECT_EQ(certain_first_isolation(from_roots({}, {{0.5, 1e-5}}), 6).kind, Kind::none);
  // Off a dyadic point the leaf holding 0.4 keeps two variations to depth 6: too close to a
  // tangent for the halvings allowed, undecided (never "none" or "one").
  const BernsteinIsolation near = certain_first_isolation(from_roots({}, {{0.4, 1e-5}}), 6);
  EXPECT_EQ(near.kind, Kind::undecided);
  // The leaf it stopped at is the depth-6 one holding 0.4: no root before it (the sequence
  // searches from there).
  EXPECT_EQ(near.lo, 25.0 / 64);
  EXPECT_EQ(near.hi, 26.0 / 64);
  // A pair 1e-8 off: P's minimum 1e-16 is within rounding, and only the clearance keeps the
  // leaves at 0.5 undecided at any depth.
  EXPECT_EQ(certain_first_isolation(from_roots({}, {{0.5, 1e-8}}), isolation_max_depth).kind,
            Kind::undecided);
  // A double root (a tangent ray): never excluded.
  EXPECT_EQ(certain_first_isolation(from_roots({0.4, 0.4, 3}), 8).kind, Kind::undecided);
}

TEST(BernsteinIsolation, AShadowRayLeavingItsSurfaceThroughAnotherSheet) {
  // P(0) tiny (the ray starts on the surface), two roots further on: b_0 = P(0) is exact, so
  // only its sign counts on the leaves starting at 0.
  for (double delta : {1e-9, 1e-13}) {
    const BernsteinIsolation through =
        certain_first_isolation(from_roots({-delta, 0.45, 0.8, 3}), 6);
    ASSERT_EQ(through.kind, Kind::one) << delta;
    EXPECT_LT(through.lo, 0.45);
    EXPECT_GT(through.hi, 0.45);
    EXPECT_LT(through.hi, 0.8);
    EXPECT_EQ(certain_first_isolation(from_roots({-delta, 1.5, 2.5}, {{0.5, 0.1}}), 6).kind,
              Kind::none)
        << delta;
  }
}

/// Random real roots in [−0.5, 1.5] (some in [0, 1]) and complex pairs, `degree` in all.
void random_roots(std::mt19937& random, int degree, std::vector<double>& roots,
                  std::vector<std::complex<double>>& pairs) {
  std::uniform_real_distribution<double> real(-0.5, 1.5), im(0.0, 0.3), unit(0, 1);
  while (static_cast<int>(roots.size() + 2 * pairs.size()) < degree) {
    if (degree - static_cast<int>(roots.size() + 2 * pairs.size()) >= 2 && unit(random) < 0.4)
      pairs.emplace_back(real(random), im(random));
    else
      roots.push_back(real(random));
  }
}

/// A polynomial of `degree` from random_roots, scaled by 1 or −2.
RayPolynomial random_polynomial(std::mt19937& random, int degree) {
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<double> roots;
  std::vector<std::complex<double>> pairs;
  random_roots(random, degree, roots, pairs);
  return from_roots(roots, pairs, unit(random) < 0.5 ? 1 : -2);
}

void expect_same_bits(const BernsteinForm& a, const BernsteinForm& b, int degree) {
  ASSERT_EQ(a.degree, b.degree);
  EXPECT_EQ(std::bit_cast<uint64_t>(a.clear), std::bit_cast<uint64_t>(b.clear)) << degree;
  for (int i = 0; i <= a.degree; ++i)
    EXPECT_EQ(std::bit_cast<uint64_t>(a.b[static_cast<size_t>(i)]),
              std::bit_cast<uint64_t>(b.b[static_cast<size_t>(i)]))
        << "degree " << degree << " b_" << i;
}

// The kernels per degree (roots/fixed_degree: 2…16) are the generic loops unrolled: the same
// sums in the same order, so the same bits; and de Casteljau's halves are P on each half.
TEST(BernsteinKernels, EveryDegreeGivesTheGenericLoopsBits) {
  std::mt19937 random(5);
  for (int degree = 1; degree <= RayPolynomial::max_degree; ++degree)
    for (int trial = 0; trial < 50; ++trial) {
      const RayPolynomial p = random_polynomial(random, degree);
      const BernsteinForm f = bernstein_form(p);
      expect_same_bits(f, generic_kernels::bernstein_form(p), degree);
      BernsteinForm left, right, generic_left, generic_right;
      bernstein_halves(f, left, right);
      generic_kernels::bernstein_halves(f, generic_left, generic_right);
      expect_same_bits(left, generic_left, degree);
      expect_same_bits(right, generic_right, degree);
      double largest = 0;
      for (int i = 0; i <= degree; ++i)
        largest = std::max(largest, std::abs(f.b[static_cast<size_t>(i)]));
      for (double s : {0.0, 0.3, 0.5, 0.9, 1.0}) {
        EXPECT_NEAR(bernstein_sum(left, s), p(0.5 * s), 1e-12 * (1 + largest)) << degree;
        EXPECT_NEAR(bernstein_sum(right, s), p(0.5 + 0.5 * s), 1e-12 * (1 + largest)) << degree;
      }
      for (int depth : {0, 2, 4, 8}) {
        const BernsteinIsolation a = certain_first_isolation(f, depth);
        const BernsteinIsolation b = generic_kernels::certain_first_isolation(f, depth);
        EXPECT_EQ(a.kind, b.kind) << degree;
        EXPECT_EQ(a.lo, b.lo) << degree;
        EXPECT_EQ(a.hi, b.hi) << degree;
        EXPECT_EQ(a.halvings, b.halvings) << degree;
      }
    }
}

/// De Casteljau's halving at ½ in long double: left[0..n] and b the halves, as
/// bernstein_halves does in double.
void halve_long(std::vector<long double>& b, std::vector<long double>& left) {
  const size_t n = b.size() - 1;
  std::vector<long double> w = b;
  left.assign(n + 1, 0);
  left[0] = w[0];
  for (size_t level = 1; level <= n; ++level) {
    for (size_t i = 0; i + level <= n; ++i) w[i] = 0.5L * (w[i] + w[i + 1]);
    left[level] = w[0];
  }
  b = w;
}

// The clearance bounds the rounding of the conversion and of isolation_max_depth halvings (the
// coefficients themselves taken as exact): the same steps in long double (64-bit mantissa,
// 2^11 times finer) stay within it of the double ones, down random paths of halves. The
// polynomials have their roots clustered round ½, so their monomial coefficients nearly cancel
// on [0, 1] (Σ|c_k| up to 10⁵ × max|b_i|): a clearance scaled by max|b_i| does not hold.
TEST(BernsteinForm, TheClearanceBoundsTheRoundingOfConversionAndHalvings) {
  std::mt19937 random(17);
  std::uniform_real_distribution<double> near_half(0.35, 0.65), unit(0, 1);
  double worst = 0;  // the largest error seen, as a fraction of the clearance
  for (int degree = 2; degree <= RayPolynomial::max_degree; ++degree)
    for (int trial = 0; trial < 40; ++trial) {
      std::vector<double> roots(static_cast<size_t>(degree));
      for (double& r : roots) r = near_half(random);
      const RayPolynomial p = from_roots(roots);
      BernsteinForm f = bernstein_form(p);
      double sum = 0;
      for (int k = 0; k <= degree; ++k) sum += std::abs(p.c[static_cast<size_t>(k)]);
      ASSERT_EQ(f.clear, bernstein_clearance(bernstein_clearance_factor(degree), sum));
      std::vector<long double> exact(static_cast<size_t>(degree) + 1), left;
      for (int i = 0; i <= degree; ++i) {
        long double b = 0;
        for (int j = 0; j <= i; ++j) {
          long double weight = 1;  // C(i, j)/C(n, j) = Π_{k<j} (i − k)/(n − k)
          for (int k = 0; k < j; ++k) weight = weight * (i - k) / (degree - k);
          b += weight * p.c[static_cast<size_t>(j)];
        }
        exact[static_cast<size_t>(i)] = b;
      }
      for (int depth = 0;; ++depth) {
        for (int i = 0; i <= degree; ++i) {
          const double error = static_cast<double>(std::abs(f.b[static_cast<size_t>(i)] -
                                                            exact[static_cast<size_t>(i)]));
          EXPECT_LE(error, f.clear) << "degree " << degree << " depth " << depth << " b_" << i;
          worst = std::max(worst, error / f.clear);
        }
        if (depth == isolation_max_depth) break;
        BernsteinForm l, r;
        bernstein_halves(f, l, r);
        halve_long(exact, left);  // exact becomes the right half
        if (unit(random) < 0.5) {
          f = l;
          exact = left;
        } else {
          f = r;
        }
      }
    }
  RecordProperty("worst_error_over_clearance", std::to_string(worst));
}

// Random polynomials of degree 2…12 from real roots and complex pairs: whatever the isolation
// decides is true of the known roots.
TEST(BernsteinIsolation, NeverWrongOnRandomPolynomials) {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> unit(0, 1);
  int decided = 0, total = 0;
  for (int degree = 2; degree <= 12; ++degree)
    for (int trial = 0; trial < 400; ++trial) {
      std::vector<double> roots;
      std::vector<std::complex<double>> pairs;
      random_roots(random, degree, roots, pairs);
      const RayPolynomial p = from_roots(roots, pairs, unit(random) < 0.5 ? 1 : -2);
      std::vector<double> inside;
      for (double r : roots)
        if (r >= 0 && r <= 1) inside.push_back(r);
      std::sort(inside.begin(), inside.end());
      const BernsteinIsolation iso = certain_first_isolation(p, 6);
      ++total;
      if (iso.kind == Kind::undecided) {
        // No root before the first leaf left undecided, a depth-6 one.
        if (!inside.empty()) {
          EXPECT_GE(inside[0], iso.lo - 1e-9) << "degree " << degree << " trial " << trial;
        }
        EXPECT_EQ(iso.hi - iso.lo, 1.0 / 64);
        EXPECT_EQ(std::fmod(iso.lo, 1.0 / 64), 0.0);
        continue;
      }
      ++decided;
      if (iso.kind == Kind::none) {
        EXPECT_TRUE(inside.empty()) << "degree " << degree << " trial " << trial;
        continue;
      }
      ASSERT_FALSE(inside.empty()) << "degree " << degree << " trial " << trial;
      // The first root lies in the leaf (to the roots' own rounding), the second beyond it.
      EXPECT_GE(inside[0], iso.lo - 1e-9) << "degree " << degree << " trial " << trial;
      EXPECT_LE(inside[0], iso.hi + 1e-9) << "degree " << degree << " trial " << trial;
      if (inside.size() > 1) {
        EXPECT_GE(inside[1], iso.hi - 1e-9) << "degree " << degree;
      }
      // The leaf is dyadic: a power-of-two width at a multiple of it.
      const double width = iso.hi - iso.lo;
      EXPECT_EQ(std::exp2(std::round(std::log2(width))), width);
      EXPECT_EQ(std::fmod(iso.lo, width), 0.0);
    }
  EXPECT_GT(decided, total / 2);  // the certificate decides most of them
}

}  // namespace
}  // namespace zs
