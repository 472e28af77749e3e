// The polynomial family: the jet restriction against explicit expansions, Sturm and Descartes
// counts on polynomials with known roots, and every strategy (sturm, descartes, closed-form,
// interval) on the same root-finding cases, in float and double.
#include "roots/polynomial.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "expr/expr.h"
#include "known_roots.h"
#include "roots/interval_solver.h"

namespace zs {
namespace {

// ---- an independent polynomial-in-s arithmetic for expected coefficients ----

using Coeffs = std::vector<double>;

Coeffs mul(const Coeffs& a, const Coeffs& b) {
  Coeffs r(a.size() + b.size() - 1, 0.0);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
  return r;
}
Coeffs add(Coeffs a, const Coeffs& b, double scale = 1) {
  if (a.size() < b.size()) a.resize(b.size(), 0.0);
  for (size_t i = 0; i < b.size(); ++i) a[i] += scale * b[i];
  return a;
}
Coeffs constant(double c) { return {c}; }
double binomial(int n, int k) {
  double r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}
/// (l0 + l1·s)^n by the binomial theorem.
Coeffs binomial_power(double l0, double l1, int n) {
  Coeffs r(static_cast<size_t>(n) + 1);
  for (int k = 0; k <= n; ++k)
    r[static_cast<size_t>(k)] = binomial(n, k) * std::pow(l0, n - k) * std::pow(l1, k);
  return r;
}

struct Ray {
  glm::dvec3 o, d;
  double t0, t1;
  /// Coordinate i as a linear form in s: o_i + (t0 + s·(t1 − t0))·d_i.
  Coeffs coord(int i) const { return {o[i] + t0 * d[i], (t1 - t0) * d[i]}; }
  RayQuery query(const expr::Tape& tape) const {
    RayQuery q;
    q.field = &tape;
    q.origin = o;
    q.direction = d;
    q.t0 = t0;
    q.t1 = t1;
    return q;
  }
};

void expect_coefficients(const std::string& equation, const Ray& ray, const Coeffs& expected) {
  const expr::Tape tape = expr::compile(equation, SourceLoc{"test", 1, 1});
  EvalStats stats;
  auto p = restrict_to_ray(ray.query(tape), stats);
  ASSERT_TRUE(p) << equation;
  EXPECT_EQ(stats.evals, 1u);
  double scale = 0;
  for (double c : expected) scale = std::max(scale, std::abs(c));
  for (size_t k = 0; k < expected.size(); ++k)
    EXPECT_NEAR(p->c[k], expected[k], 1e-13 * scale) << equation << " coefficient " << k;
  for (size_t k = expected.size(); k <= RayPolynomial::max_degree; ++k)
    EXPECT_NEAR(p->c[k], 0.0, 1e-13 * scale) << equation << " coefficient " << k;
}

TEST(Restriction, CoefficientsMatchExplicitExpansions) {
  const Ray ray{{0.3, -1.2, 0.7}, {0.48, 0.6, -0.64}, 0.25, 2.5};
  const Coeffs x = ray.coord(0), y = ray.coord(1), z = ray.coord(2);
  // x^8: the binomial theorem directly.
  expect_coefficients("x^8", ray, binomial_power(x[0], x[1], 8));
  // (x + 2y − z + 0.5)^5: a power of one linear form.
  const Coeffs l = add(add(add(x, y, 2), z, -1), constant(0.5));
  expect_coefficients("(x + 2*y - z + 0.5)^5", ray, binomial_power(l[0], l[1], 5));
  // x·y·z: a product of three linear forms.
  expect_coefficients("x*y*z", ray, mul(mul(x, y), z));
  // The sphere: |o|² − 1 + 2(o·d)s + |d|²s².
  const Coeffs r2 = add(add(mul(x, x), mul(y, y)), mul(z, z));
  expect_coefficients("x^2 + y^2 + z^2 - 1", ray, add(r2, constant(-1)));
  // The torus R = 1, r = 0.5: (|p|² + R² − r²)² − 4R²(x² + y²).
  const Coeffs q = add(r2, constant(0.75));
  expect_coefficients("(x^2 + y^2 + z^2 + 0.75)^2 - 4*(x^2 + y^2)", ray,
                      add(mul(q, q), add(mul(x, x), mul(y, y)), -4));
  // A sextic: (x² − 1)(y² − 2)(z² − 3).
  expect_coefficients("(x^2 - 1)*(y^2 - 2)*(z^2 - 3)", ray,
                      mul(mul(add(mul(x, x), constant(-1)), add(mul(y, y), constant(-2))),
                          add(mul(z, z), constant(-3))));
  // Degree 7 with a quotient by a constant: x³y⁴/2 − z.
  expect_coefficients("x^3*y^4/2 - z", ray,
                      add(add({}, mul(binomial_power(x[0], x[1], 3), binomial_power(y[0], y[1], 4)), 0.5), z, -1));
}

TEST(Restriction, JetSizeIsTheSmallestThatHoldsTheDegree) {
  EXPECT_EQ(jet_size_for_degree(1), 2);
  EXPECT_EQ(jet_size_for_degree(4), 4);
  EXPECT_EQ(jet_size_for_degree(5), 6);
  EXPECT_EQ(jet_size_for_degree(9), 12);
  EXPECT_EQ(jet_size_for_degree(16), 16);
  EXPECT_EQ(jet_size_for_degree(17), 0);
  EXPECT_EQ(jet_size_for_degree(-1), 0);
}

TEST(Restriction, VanishingLeadingTermsAreTrimmed) {
  // A ray along the axis of the cylinder x² + y² = 1: g is constant in s.
  const expr::Tape tape = expr::compile("x^2 + y^2 - 1", SourceLoc{});
  const Ray ray{{0.5, 0, -2}, {0, 0, 1}, 0, 4};
  EvalStats stats;
  auto p = restrict_to_ray(ray.query(tape), stats);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->degree, 0);
  EXPECT_DOUBLE_EQ(p->c[0], -0.75);
}

/// The polynomial lead·Π (s − r_i) on [0, 1].
RayPolynomial from_roots(const std::vector<double>& roots, double lead = 1) {
  return testing_support::from_roots(roots, {}, lead);
}

TEST(Sturm, CountsDistinctRoots) {
  const SturmSequence simple(from_roots({0.2, 0.45, 0.9}));
  EXPECT_EQ(simple.count(0, 1), 3);
  EXPECT_EQ(simple.count(0, 0.3), 1);
  EXPECT_EQ(simple.count(0.3, 0.5), 1);
  EXPECT_EQ(simple.count(0.91, 1), 0);
  EXPECT_EQ(simple.count(0, 0.45), 2);  // (a, b] includes b
  // Roots 1, 1.001, 1.002 on t ∈ [0, 2]: s = 0.5, 0.5005, 0.501.
  const SturmSequence cluster(from_roots({0.5, 0.5005, 0.501, 1.7}));
  EXPECT_EQ(cluster.count(0, 1), 3);
  EXPECT_EQ(cluster.count(0, 0.50025), 1);
  EXPECT_EQ(cluster.count(0.50025, 0.50075), 1);
  // A double root counts once: (s − 0.3)²(s − 0.7).
  const SturmSequence twice(from_roots({0.3, 0.3, 0.7}, 2.5));
  EXPECT_EQ(twice.count(0, 1), 2);
  EXPECT_EQ(twice.count(0, 0.5), 1);
  // No real roots: s² + 1 and (s − 0.5)² + 0.01.
  EXPECT_EQ(SturmSequence(from_roots({})).count(0, 1), 0);
  RayPolynomial none = from_roots({0.5, 0.5});
  none.c[0] += 0.01;
  EXPECT_EQ(SturmSequence(none).count(0, 1), 0);
}

TEST(Descartes, BernsteinVariationsBoundTheRoots) {
  auto variations = [](const RayPolynomial& p) {
    const auto b = bernstein_coefficients(p);
    return sign_variations(b.data(), p.degree);
  };
  EXPECT_EQ(variations(from_roots({0.4})), 1);
  EXPECT_EQ(variations(from_roots({1.5, -0.5})), 0);
  EXPECT_EQ(variations(from_roots({0.2, 0.45, 0.9})), 3);
  EXPECT_EQ(variations(from_roots({0.5, 0.5005, 0.501})), 3);  // exact: V ≤ degree
  EXPECT_EQ(variations(from_roots({0.3, 0.3, 0.7})), 3);       // multiplicity counts
  // Bernstein coefficients of P reproduce P at the ends.
  const RayPolynomial p = from_roots({0.2, 0.45, 0.9}, -3);
  const auto b = bernstein_coefficients(p);
  EXPECT_NEAR(b[0], p(0.0), 1e-15);
  EXPECT_NEAR(b[3], p(1.0), 1e-15);
}

TEST(ClosedForm, RootsOfEachDegree) {
  auto sorted = [](std::vector<double> r) {
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end(), [](double a, double b) { return std::abs(a - b) < 1e-9; }),
            r.end());
    return r;
  };
  const std::vector<std::vector<double>> cases = {
      {0.3}, {0.2, 0.7}, {-1.0, 0.25, 0.6}, {0.1, 0.4, 0.5, 0.95}, {0.3, 0.3}, {0.5, 0.5, -2}};
  for (const auto& roots : cases) {
    auto found = sorted(closed_form_roots(from_roots(roots, 1.7), 2));
    auto expected = sorted(roots);
    ASSERT_EQ(found.size(), expected.size()) << roots.size();
    for (size_t i = 0; i < found.size(); ++i) EXPECT_NEAR(found[i], expected[i], 1e-7);
  }
  // One real root and a complex pair (Cardano), and a quartic with no real root.
  RayPolynomial one;
  const Coeffs c = mul({-0.4, 1}, {1, 0, 1});
  one.degree = 3;
  for (size_t k = 0; k < 4; ++k) one.c[k] = c[k];
  auto r = closed_form_roots(one, 2);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NEAR(r[0], 0.4, 1e-12);
  RayPolynomial none;
  const Coeffs n4 = mul({1, 0, 1}, {2, 1, 1});
  none.degree = 4;
  for (size_t k = 0; k < 5; ++k) none.c[k] = n4[k];
  EXPECT_TRUE(closed_form_roots(none, 2).empty());
}

// ---- every strategy on the same cases ----

struct Case {
  std::string strategy;
  Precision precision;
};

class EveryStrategy : public ::testing::TestWithParam<Case> {
 protected:
  /// The strategy with its defaults for a unit-diagonal object, tolerance as given.
  std::unique_ptr<RootFinder> make(double tolerance = 1e-10) const {
    const StrategyInfo* info = find_strategy(GetParam().strategy);
    EXPECT_NE(info, nullptr);
    StrategyContext context{1.0};
    context.precision = GetParam().precision;
    std::vector<std::string> warnings;
    context.warnings = &warnings;
    std::map<std::string, double> given;
    if (info->find_option("tolerance")) given["tolerance"] = tolerance;
    return info->create(info->resolve(given, context), context);
  }
  double tolerance() const { return GetParam().precision == Precision::single && GetParam().strategy == "interval" ? 1e-6 : 1e-10; }
  bool is_interval() const { return GetParam().strategy == "interval"; }
};

struct Line {
  expr::Tape tape;
  RayQuery query;
  Line(const std::string& f, double t0, double t1) : tape(expr::compile(f, SourceLoc{"test", 1, 1})) {
    query.field = &tape;
    query.origin = {0, 0, 0};
    query.direction = {1, 0, 0};
    query.t0 = t0;
    query.t1 = t1;
  }
};

TEST_P(EveryStrategy, SimpleRootToTolerance) {
  Line g("x^2 - 2", 0, 3);
  EvalStats stats;
  auto r = make(tolerance())->first_root(g.query, stats);
  ASSERT_TRUE(r);
  const double slack = GetParam().precision == Precision::single && is_interval() ? 1e-6 : 1e-12;
  EXPECT_LE(r->t, std::sqrt(2.0) + slack);
  EXPECT_GE(r->t + r->t_err, std::sqrt(2.0) - slack);
  EXPECT_LE(r->t_err, std::max(tolerance(), 1e-9));
  EXPECT_GE(stats.evals, 1u);
  if (!is_interval()) {
    EXPECT_EQ(stats.evals, 1u);  // the restriction is the one evaluation
  }
}

TEST_P(EveryStrategy, FirstOfSeveralAndClusteredRoots) {
  EvalStats stats;
  Line several("(x - 1.1) * (x - 2.2) * (x - 3.3)", 0, 4);
  auto r = make(tolerance())->first_root(several.query, stats);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->t, 1.1, 1e-6);
  Line cluster("(x - 1) * (x - 1.001) * (x - 1.002)", 0, 2);
  r = make(tolerance())->first_root(cluster.query, stats);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->t, 1.0, 1e-6);
  EXPECT_EQ(stats.unresolved, 0u);
}

TEST_P(EveryStrategy, NoRootAndRootJustPastTheEnd) {
  EvalStats stats;
  for (const char* f : {"x^2 + 1", "x - 1.001", "(x - 1.0001) * (x + 3)", "(x - 0.5)^2 + 0.01"}) {
    Line g(f, 0, 1);
    EXPECT_FALSE(make()->first_root(g.query, stats)) << f;
    EXPECT_FALSE(make()->any_root(g.query, stats)) << f;
  }
  EXPECT_EQ(stats.unresolved, 0u);
}

TEST_P(EveryStrategy, RootAtEachEnd) {
  EvalStats stats;
  Line start("(x - 0.25) * (x + 2)", 0.25, 1);
  auto r = make()->first_root(start.query, stats);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->t, 0.25, 1e-12);
  Line end("(x - 1) * (x + 2)", 0, 1);
  r = make()->first_root(end.query, stats);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->t, 1.0, 1e-9);
  EXPECT_TRUE(make()->any_root(end.query, stats));
}

TEST_P(EveryStrategy, TangentDoubleRoot) {
  // A ray grazing the torus R = 1, r = 0.25 at its outer equator: g = x²(x² + 1), a double root
  // at x = 0 (t = 2) and no other real root.
  const expr::Tape torus = expr::compile("(x^2 + y^2 + z^2 + 0.9375)^2 - 4*(x^2 + y^2)", SourceLoc{});
  RayQuery q;
  q.field = &torus;
  q.origin = {-2, 1.25, 0};
  q.direction = {1, 0, 0};
  q.t0 = 0;
  q.t1 = 4;
  EvalStats stats;
  auto r = make(1e-7)->first_root(q, stats);
  // Documented behaviour: sturm counts the double root; descartes decides it at the critical
  // point (|P| ≤ error bound); closed-form keeps a double root whose discriminant is zero
  // within its rounding; interval reaches the tolerance without a sign change: unresolved.
  ASSERT_TRUE(r) << GetParam().strategy;
  if (is_interval() && GetParam().precision == Precision::single) {
    // In float, (2.5 + x²)² − 6.25 − 4x² cancels to rounding noise for |x| ≲ √ulp(6.25) ≈ 7e-4:
    // the float function really changes sign there, and that sign change is found.
    EXPECT_NEAR(r->t, 2.0, 1e-3);
  } else {
    EXPECT_NEAR(r->t, 2.0, 1e-5);
    EXPECT_EQ(stats.unresolved, is_interval() ? 1u : 0u);
  }
  EXPECT_TRUE(make(1e-7)->any_root(q, stats));
  // Lifted by 1e-3 the ray misses: no strategy may report it.
  q.origin.y = 1.251;
  EvalStats miss;
  EXPECT_FALSE(make(1e-7)->first_root(q, miss)) << GetParam().strategy;
}

TEST_P(EveryStrategy, AgreesWithTheOthersOnRandomTorusRays) {
  // First roots on random rays through a torus's bounds, against sturm in double.
  const expr::Tape torus = expr::compile("(x^2 + y^2 + z^2 + 0.9375)^2 - 4*(x^2 + y^2)", SourceLoc{});
  SturmFinder sturm(PolynomialOptions{1e-12, 60});
  const auto finder = make(tolerance());
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1, 1);
  int hits = 0;
  for (int i = 0; i < 300; ++i) {
    RayQuery q;
    q.field = &torus;
    q.origin = {2 * u(rng), 2 * u(rng), 2};
    glm::dvec3 target{1.2 * u(rng), 1.2 * u(rng), 0.3 * u(rng)};
    q.direction = target - q.origin;
    q.direction /= std::sqrt(q.direction.x * q.direction.x + q.direction.y * q.direction.y +
                             q.direction.z * q.direction.z);
    q.t0 = 0;
    q.t1 = 5;
    EvalStats s1, s2;
    auto expected = sturm.first_root(q, s1);
    auto got = finder->first_root(q, s2);
    ASSERT_EQ(expected.has_value(), got.has_value()) << GetParam().strategy << " ray " << i;
    if (expected) {
      ++hits;
      EXPECT_NEAR(got->t, expected->t, GetParam().precision == Precision::single ? 1e-5 : 1e-8)
          << GetParam().strategy << " ray " << i;
    }
  }
  EXPECT_GT(hits, 50);
}

INSTANTIATE_TEST_SUITE_P(
    Strategies, EveryStrategy,
    ::testing::Values(Case{"interval", Precision::double_}, Case{"interval", Precision::single},
                      Case{"sturm", Precision::double_}, Case{"sturm", Precision::single},
                      Case{"descartes", Precision::double_}, Case{"descartes", Precision::single},
                      Case{"closed-form", Precision::double_},
                      Case{"closed-form", Precision::single}),
    [](const auto& param_info) {
      std::string name = param_info.param.strategy + "_" + to_string(param_info.param.precision);
      for (char& c : name)
        if (c == '-') c = '_';
      return name;
    });

TEST(PolynomialStrategies, RegisteredWithLimitsAndAFloatWarning) {
  const StrategyInfo* sturm = find_strategy("sturm");
  const StrategyInfo* descartes = find_strategy("descartes");
  const StrategyInfo* closed = find_strategy("closed-form");
  ASSERT_TRUE(sturm && descartes && closed);
  EXPECT_TRUE(sturm->polynomial_only);
  EXPECT_EQ(sturm->max_degree, RayPolynomial::max_degree);
  EXPECT_EQ(closed->max_degree, 4);
  EXPECT_DOUBLE_EQ(closed->resolve({}, StrategyContext{}).at("polish"), 2);
  const expr::Tape sextic = expr::compile("x^6 + y^6 + z^6 - 1", SourceLoc{});
  const expr::Tape wavy = expr::compile("sin(x) - y", SourceLoc{});
  EXPECT_EQ(sturm->cannot_serve(sextic), "");
  EXPECT_NE(closed->cannot_serve(sextic), "");
  EXPECT_NE(descartes->cannot_serve(wavy), "");
  StrategyContext context{2.0};
  context.precision = Precision::single;
  std::vector<std::string> warnings;
  context.warnings = &warnings;
  auto created = sturm->create(sturm->resolve({}, context), context);
  ASSERT_NE(created, nullptr);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("double"), std::string::npos);
}

// Two camera rays of Endraß's octic (catalogue camera, 256², pixels (99, 89) and (183, 177)),
// restricted to s ∈ [0, 1], where the double-precision Sturm sequence's counts go wrong: its
// variations run 4, 3, 4, 3 across the first pair of roots, and it counts a root at a clear
// minimum (|P| ≥ 0.49) of the second. Expected roots: mpmath polyroots at 50 digits of these
// very coefficients (the first ray: 0.38712735839456054 and 0.41127351760412477; the second
// none in [0, 1]), derived again by tests/roots/endrass_roots.py (ctest endrass_roots), which
// reads the coefficients from this file.
TEST(PolynomialStrategies, SignsOverruleRoundedSturmCounts) {
  auto ray = [](std::vector<double> c) {
    RayPolynomial p;
    p.degree = static_cast<int>(c.size()) - 1;
    for (size_t k = 0; k < c.size(); ++k) p.c[k] = c[k];
    p.t0 = 0;
    p.span = 1;
    return p;
  };
  const RayPolynomial pair = ray({1026.3587628138141, -8628.3820301850974, 25243.459262343014, -21709.588620710267, -35081.19018539878, 92180.849432950316, -75660.674054152478, 24949.631386924608, -2219.5737036223945});
  const RayPolynomial phantom = ray({246.92945222495973, -992.90979624574379, 2674.531753470008, -9485.8007915220514, 11108.366544350451, 23579.012418279333, -53894.937021877195, 15726.594169858115, 14154.145692063783});
  for (const char* name : {"sturm", "descartes"}) {
    const StrategyInfo* info = find_strategy(name);
    ASSERT_NE(info, nullptr);
    StrategyContext context{1.0};
    std::vector<std::string> warnings;
    context.warnings = &warnings;
    const auto finder = info->create(info->resolve({{"tolerance", 1e-12}}, context), context);
    RayQuery q;
    q.t0 = 0;
    q.t1 = 1;
    EvalStats stats;
    q.polynomial = &pair;
    const auto r = finder->first_root(q, stats);
    ASSERT_TRUE(r) << name;
    EXPECT_NEAR(r->t, 0.38712735839456054, 1e-10) << name;
    EXPECT_TRUE(finder->any_root(q, stats)) << name;
    q.polynomial = &phantom;
    EXPECT_FALSE(finder->first_root(q, stats)) << name;
    EXPECT_FALSE(finder->any_root(q, stats)) << name;
  }
}

TEST(PolynomialStrategies, HighDegreeSturmAndDescartes) {
  // Degree 10: roots at 0.3, 0.31 … and a pair outside: first root 0.3 in t.
  std::string f = "1";
  for (double r : {0.3, 0.31, 0.5, 0.7, 0.9, 1.2, 1.4, -0.5, -1.0, 2.5}) f += "*(x - " + std::to_string(r) + ")";
  Line g(f, 0, 2);
  for (const char* name : {"sturm", "descartes"}) {
    const StrategyInfo* info = find_strategy(name);
    auto finder = info->create(info->resolve({{"tolerance", 1e-11}}, StrategyContext{}), StrategyContext{});
    EvalStats stats;
    auto r = finder->first_root(g.query, stats);
    ASSERT_TRUE(r) << name;
    EXPECT_NEAR(r->t, 0.3, 1e-9) << name;
  }
}

}  // namespace
}  // namespace zs
