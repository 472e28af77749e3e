// The uniform march samples g a block of lanes at a time (roots/ray_batch.h); its answers must be
// those of the march written one sample at a time: the same first sign change among the same
// sample points, refined by the same multisection, to the same bits — and the same work counted.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <limits>
#include <optional>
#include <random>
#include <string>

#include "expr/expr.h"
#include "roots/march.h"
#include "roots/ray_batch.h"
#include "roots/refine.h"

namespace zs {
namespace {

/// march-bisect one sample at a time, from its definition (MarchOptions, roots/march.h): n =
/// ⌈span/step⌉ steps, t_i = t0 + i·h (t_n = t1), the first sign change refined by its
/// bisection in the lanes (multisect, tested on its own in march_refiners_test). For fields
/// finite along the ray (the cases below), where no NaN rule applies.
template <class T>
std::optional<Root> one_by_one(const RayQuery& q, const MarchOptions& opt, EvalStats& stats) {
  const RayFunction<T> g(q, stats);
  const double span = q.t1 - q.t0;
  const long n = std::max(1L, static_cast<long>(std::ceil(span / opt.step)));
  const T t0 = static_cast<T>(q.t0), t1 = static_cast<T>(q.t1);
  const T h = static_cast<T>(span / static_cast<double>(n));
  T ta = t0, ga = g(ta);
  if (ga == 0) return Root{static_cast<double>(ta), 0};
  for (long i = 1; i <= n; ++i) {
    const T tb = i == n ? t1 : t0 + static_cast<T>(i) * h;
    const T gb = g(tb);
    if (changes_sign(ga, gb))
      if (auto br = multisect(RayBatch<T>(q), g, Bracket<T>{ta, tb, ga, gb},
                              RefineOptions{opt.tolerance, 100}, stats))
        return to_root(*br);
    ta = tb;
    ga = gb;
  }
  return std::nullopt;
}

struct Case {
  const char* name;
  const char* equation;
  double radius;  ///< rays start on a sphere of this radius and aim inside it
};

const Case cases[] = {
    {"gyroid", "sin(2*x)*cos(2*y) + sin(2*y)*cos(2*z) + sin(2*z)*cos(2*x)", 3},
    {"smooth_union", "smin(length(x, y, z) - 0.7, length(length(x, z) - 1.1, y) - 0.25, 0.2)", 1.6},
    {"kummer",
     "(x^2 + y^2 + z^2 - 1.69)^2 - 2.5*(1 - z - sqrt(2)*x)*(1 - z + sqrt(2)*x)*"
     "(1 + z + sqrt(2)*y)*(1 + z - sqrt(2)*y)",
     2.4},
    {"rounded_box",
     "length(max(abs(x) - 0.5, 0), max(abs(y) - 0.3, 0), max(abs(z) - 0.4, 0)) + "
     "min(max(abs(x) - 0.5, max(abs(y) - 0.3, abs(z) - 0.4)), 0) - 0.1",
     1.2},
};

template <class T>
void check_rays(const Case& c, double step) {
  SCOPED_TRACE(std::string(c.name) + (sizeof(T) == 8 ? " double" : " float"));
  const expr::Tape tape = expr::compile(c.equation, SourceLoc{});
  MarchOptions opt;
  opt.step = step;
  opt.tolerance = 1e-9;
  opt.precision = sizeof(T) == 8 ? Precision::double_ : Precision::single;
  const UniformMarch march(opt);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  int hits = 0, rays = 0;
  for (; rays < 400; ++rays) {
    const glm::dvec3 from = glm::normalize(glm::dvec3(normal(rng), normal(rng), normal(rng)));
    const glm::dvec3 to(normal(rng) * 0.3, normal(rng) * 0.3, normal(rng) * 0.3);
    RayQuery q;
    q.field = &tape;
    q.origin = from * c.radius;
    q.direction = glm::normalize(to - q.origin);
    q.t0 = 0;
    q.t1 = 2 * c.radius;
    EvalStats batched, single;
    const std::optional<Root> got = march.first_root(q, batched);
    const std::optional<Root> want = one_by_one<T>(q, opt, single);
    ASSERT_EQ(got.has_value(), want.has_value()) << "ray " << rays;
    if (got) {
      ++hits;
      EXPECT_EQ(got->t, want->t) << "ray " << rays;  // the same bits, not merely close
      EXPECT_EQ(got->t_err, want->t_err) << "ray " << rays;
    }
    // The samples the scan used, no more: evaluations past the sign change are not counted.
    EXPECT_EQ(batched.evals, single.evals) << "ray " << rays;
    EvalStats shadow;
    EXPECT_EQ(march.any_root(q, shadow), want.has_value()) << "ray " << rays;
  }
  EXPECT_GT(hits, rays / 8);  // the rays do meet the surface …
  EXPECT_LT(hits, rays);      // … and some miss it, so both outcomes are compared
}

TEST(MarchBatch, AnswersAreTheOneByOneMarchsBitForBit) {
  for (const Case& c : cases) {
    // Steps that leave a partial last block, and ones that fill many blocks.
    for (double step : {0.3, 0.01}) {
      check_rays<double>(c, step);
      check_rays<float>(c, step);
    }
  }
}

TEST(MarchBatch, BlockValuesAreTheRayFunctionsValues) {
  // Each lane of RayBatch is RayFunction at that t, NaN and ±inf included (log, 1/x, pow of a
  // negative base): bit for bit where the batch calls libm lane by lane (pow, atan2: 8 lanes) or
  // runs arithmetic (16 lanes); within Highway's vector log's 2 ulp per call (tests/expr, "vector
  // math"), carried through the sum, for log (16 lanes since it is a vector op).
  const struct {
    const char* equation;
    int lanes;
    bool exact;
  } fields[] = {{"pow(x + 0.5, 1.5) + atan2(y, z)*z", expr::batch_width_narrow, true},
                {"log(x) + log(y + 1)*z", expr::batch_width_wide, false},
                {"1/x + 1/(y - 0.5) + z^3 - sqrt(x)", expr::batch_width_wide, true}};
  for (const auto& field : fields) {
    SCOPED_TRACE(field.equation);
    const expr::Tape tape = expr::compile(field.equation, SourceLoc{});
    RayQuery q;
    q.field = &tape;
    q.origin = {-1, -1.2, 0.3};
    q.direction = {0.8, 0.6, 0};
    EvalStats stats;
    const RayFunction<double> g(q, stats);
    const RayBatch<double> batch(q);
    const int lanes = batch.lanes();
    EXPECT_EQ(lanes, field.lanes);
    double t[RayBatch<double>::max_lanes], out[RayBatch<double>::max_lanes];
    for (int l = 0; l < lanes; ++l) t[l] = 0.3125 * l;  // x across 0, y across −1 and 0.5
    batch(t, out);
    int nonfinite = 0;
    for (int l = 0; l < lanes; ++l) {
      const double want = g(t[l]);
      nonfinite += !std::isfinite(want);
      if (std::isnan(want)) {
        EXPECT_TRUE(std::isnan(out[l])) << l;
      } else if (field.exact || !std::isfinite(want)) {
        EXPECT_EQ(out[l], want) << l;
      } else {
        // Two logs of ≤ 2 ulp each, one scaled by |z| = 0.3, and the sum's own rounding.
        const double x = q.origin.x + t[l] * q.direction.x, y = q.origin.y + t[l] * q.direction.y;
        const double bound =
            (2 * std::abs(std::log(x)) + 0.6 * std::abs(std::log(y + 1)) + std::abs(want)) * 0x1p-52;
        EXPECT_NEAR(out[l], want, bound) << l;
      }
    }
    EXPECT_GE(nonfinite, 2);
  }
}

/// A ray along +x from (x0, 0.3, 0.1) through `equation`.
RayQuery along_x(const expr::Tape& tape, double x0) {
  RayQuery q;
  q.field = &tape;
  q.origin = {x0, 0.3, 0.1};
  q.direction = {1, 0, 0};
  q.t0 = 0;
  q.t1 = 4;
  return q;
}

TEST(Multisect, NarrowsToTheToleranceAroundTheClosedFormRoot) {
  // The unit sphere from x = −2: (t − 2)² = 1 − 0.09 − 0.01, the first root t = 2 − √0.9.
  const expr::Tape tape = expr::compile("x^2 + y^2 + z^2 - 1", SourceLoc{});
  const RayQuery q = along_x(tape, -2);
  const double root = 2 - std::sqrt(0.9);
  for (const double tolerance : {1e-3, 1e-9, 1e-15}) {
    SCOPED_TRACE(tolerance);
    EvalStats stats;
    const RayFunction<double> g(q, stats);
    const auto br = multisect(RayBatch<double>(q), g, Bracket<double>{0.5, 1.5, g(0.5), g(1.5)},
                              RefineOptions{tolerance, 100}, stats);
    ASSERT_TRUE(br);
    EXPECT_LE(br->a, root + 1e-15);
    EXPECT_GE(br->b, root - 1e-15);
    EXPECT_LE(br->b - br->a, std::max(tolerance, 4 * std::numeric_limits<double>::epsilon()));
    EXPECT_GT(br->ga, 0);
    EXPECT_LT(br->gb, 0);
    // At most 8 points a pass, each pass a ninth of the bracket, bisection for the last ulps.
    const double passes = std::ceil(std::log(1 / std::max(tolerance, 1e-14)) / std::log(9.0));
    EXPECT_LE(stats.refine_iterations, 8 * passes + 8);
  }
}

TEST(Multisect, AFarEndOnlyUndefinedIsNoRootAndASignChangeBeforeItIs) {
  // sqrt(x) + 1 > 0 wherever it is defined (x ≥ 0): from x = 1 into x < 0 there is an edge of
  // the domain, not a root. sqrt(x) − 0.5 changes sign at x = 0.25 before the edge.
  const expr::Tape positive = expr::compile("sqrt(x) + 1", SourceLoc{});
  const expr::Tape crossing = expr::compile("sqrt(x) - 0.5", SourceLoc{});
  for (const expr::Tape* tape : {&positive, &crossing}) {
    const RayQuery q = along_x(*tape, 1);
    RayQuery back = q;
    back.direction = {-1, 0, 0};
    EvalStats stats;
    const RayFunction<double> g(back, stats);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    ASSERT_TRUE(std::isnan(g(2)));
    const auto br = multisect(RayBatch<double>(back), g, Bracket<double>{0, 2, g(0), nan, true},
                              RefineOptions{1e-12, 100}, stats);
    if (tape == &positive) {
      EXPECT_FALSE(br);
    } else {
      ASSERT_TRUE(br);
      EXPECT_NEAR(br->a, 0.75, 1e-11);  // x = 1 − t = 0.25
    }
  }
}

}  // namespace
}  // namespace zs
