// The wide march (roots/march_wide) searches up to eight rays in one block of lanes; each ray's
// answer and work must be those of UniformMarch::first_root (any_root) over its runs in turn:
// the same root to the bit, the same counts, for every refiner — or, where a ray meets a NaN
// sample, the ray handed back with nothing counted. Checked on polynomial, trigonometric and
// distance fields, rays cut into runs with gaps, every packet size (blocks of 8, 16 and 64
// lanes), float and double, every Highway target, a step budget, and against the closed-form
// roots of a sphere.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "hwy/targets.h"
#include "../support/hwy_targets.h"

#include "expr/expr.h"
#include "roots/march.h"
#include "roots/march_wide.h"

namespace zs {
namespace {

/// first_root (any_root) over the runs in order, as ImplicitObject searches a ray's runs.
struct Reference {
  std::optional<Root> root;
  bool any = false;
  int run = -1;
};

Reference one_run_at_a_time(const UniformMarch& march, const RayQuery& q,
                            const std::vector<double>& runs, EvalStats& first, EvalStats& any) {
  Reference r;
  for (size_t k = 0; k + 1 < runs.size() && !r.root; k += 2) {
    RayQuery run = q;
    run.t0 = runs[k];
    run.t1 = runs[k + 1];
    r.root = march.first_root(run, first);
    if (r.root) r.run = static_cast<int>(k / 2);
  }
  for (size_t k = 0; k + 1 < runs.size() && !r.any; k += 2) {
    RayQuery run = q;
    run.t0 = runs[k];
    run.t1 = runs[k + 1];
    r.any = march.any_root(run, any);
  }
  return r;
}

void expect_same_counts(const EvalStats& got, const EvalStats& want, const std::string& what) {
  EXPECT_EQ(got.evals, want.evals) << what;
  EXPECT_EQ(got.steps, want.steps) << what;
  EXPECT_EQ(got.refine_iterations, want.refine_iterations) << what;
  EXPECT_EQ(got.brackets, want.brackets) << what;
  EXPECT_EQ(got.nonfinite, want.nonfinite) << what;
  EXPECT_EQ(got.budget_exhausted, want.budget_exhausted) << what;
}

struct Case {
  const char* name;
  const char* equation;
  double radius;  ///< rays start on a sphere of this radius and aim inside it
};

const Case cases[] = {
    {"sphere", "x^2 + y^2 + z^2 - 1", 1.6},
    {"barth_sextic",
     "4.23606797749979*(x^2 + y^2 + z^2 - 1)^2 - 4*(2.618033988749895*x^2 - y^2)*"
     "(2.618033988749895*y^2 - z^2)*(2.618033988749895*z^2 - x^2)",
     1.8},
    {"gyroid", "sin(2*x)*cos(2*y) + sin(2*y)*cos(2*z) + sin(2*z)*cos(2*x)", 3},
    {"rounded_box",
     "length(max(abs(x) - 0.5, 0), max(abs(y) - 0.3, 0), max(abs(z) - 0.4, 0)) + "
     "min(max(abs(x) - 0.5, max(abs(y) - 0.3, abs(z) - 0.4)), 0) - 0.1",
     1.2},
    // NaN where x < −0.2: rays that sample there go back to the one-ray march.
    {"sqrt_domain", "sqrt(x + 0.2) - 0.6 + 0.3*y*y", 1.5},
    // ±inf at x = 0.3 exactly for a few samples, and a pole the march brackets.
    {"pole", "1/(x - 0.3) + 2 - z", 1.5},
};

/// Runs that cover [0, t1] in one piece, or in up to four pieces with gaps, some empty.
std::vector<double> random_runs(std::mt19937_64& rng, double t1) {
  std::uniform_int_distribution<int> pieces(0, 4);
  const int n = pieces(rng);
  if (n == 0) return {0, t1};
  std::uniform_real_distribution<double> u(0, t1);
  std::vector<double> cuts;
  for (int i = 0; i < 2 * n; ++i) cuts.push_back(u(rng));
  std::sort(cuts.begin(), cuts.end());
  if (n >= 3) cuts[3] = cuts[2];  // an empty run: no samples, as UniformBrackets takes it
  return cuts;
}

void check_case(const Case& c, const MarchOptions& opt, int packet, int& handed_back, int& hits) {
  const expr::Tape tape = expr::compile(c.equation, SourceLoc{});
  const UniformMarch march(opt);
  ASSERT_TRUE(march.has_wide_path());
  std::mt19937_64 rng(11 + packet);
  std::normal_distribution<double> normal;
  for (int batch = 0; batch < 40; ++batch) {
    RayQuery queries[max_wide_rays];
    std::vector<double> runs[max_wide_rays];
    WideRay rays[max_wide_rays];
    for (int i = 0; i < packet; ++i) {
      const glm::dvec3 from = glm::normalize(glm::dvec3(normal(rng), normal(rng), normal(rng)));
      const glm::dvec3 to(normal(rng) * 0.3, normal(rng) * 0.3, normal(rng) * 0.3);
      RayQuery& q = queries[i];
      q.field = &tape;
      q.origin = from * c.radius;
      q.direction = glm::normalize(to - q.origin);
      q.t0 = 0;
      q.t1 = 2 * c.radius;
      runs[i] = random_runs(rng, q.t1);
      rays[i] = WideRay{&q, runs[i].data(), static_cast<int>(runs[i].size() / 2)};
    }
    for (WideSearch search : {WideSearch::first, WideSearch::any}) {
      WideResult results[max_wide_rays];
      EvalStats work[max_wide_rays];
      EvalStats* work_of[max_wide_rays];
      for (int i = 0; i < packet; ++i) work_of[i] = &work[i];
      march_wide(opt, search, rays, packet, results, work_of);
      for (int i = 0; i < packet; ++i) {
        const std::string what = std::string(c.name) + " batch " + std::to_string(batch) + " ray " +
                                 std::to_string(i) + (search == WideSearch::any ? " any" : " first");
        EvalStats first, any;
        const Reference want = one_run_at_a_time(march, queries[i], runs[i], first, any);
        if (results[i].outcome == WideOutcome::scalar) {
          // Handed back only for a NaN sample, and nothing counted.
          ++handed_back;
          EXPECT_GT(search == WideSearch::any ? any.nonfinite : first.nonfinite, 0u) << what;
          expect_same_counts(work[i], EvalStats{}, what);
          continue;
        }
        if (search == WideSearch::first) {
          ASSERT_EQ(results[i].outcome == WideOutcome::root, want.root.has_value()) << what;
          if (want.root) {
            ++hits;
            EXPECT_EQ(results[i].root.t, want.root->t) << what;  // the same bits
            EXPECT_EQ(results[i].root.t_err, want.root->t_err) << what;
            EXPECT_EQ(results[i].run, want.run) << what;
          }
          expect_same_counts(work[i], first, what);
        } else {
          EXPECT_EQ(results[i].outcome == WideOutcome::root, want.any) << what;
          expect_same_counts(work[i], any, what);
        }
      }
    }
  }
}

TEST(MarchWide, EachRayIsTheOneRayMarchOverItsRuns) {
  MarchOptions opt;
  opt.tolerance = 1e-9;
  const std::vector<int64_t> list = testing_support::hwy_targets();
  EXPECT_GE(list.size(), 2u);
  for (int64_t target : list)
  for (const Case& c : cases) {
    hwy::SetSupportedTargetsForTest(target);
    SCOPED_TRACE(hwy::TargetName(target));
    int handed_back = 0, hits = 0;
    // Every packet size: blocks of 8, 16, 64 and 128 lanes, some padded; double and float;
    // every refiner (bisection in the lanes, the others one point at a time).
    for (Precision precision : {Precision::double_, Precision::single})
      for (int packet = 1; packet <= max_wide_rays; ++packet) {
        opt.precision = precision;
        opt.step = packet % 2 ? 0.01 : 0.07;
        opt.refiner = static_cast<BracketRefiner>(packet % 4);
        check_case(c, opt, packet, handed_back, hits);
      }
    hwy::SetSupportedTargetsForTest(0);
    SCOPED_TRACE(c.name);
    EXPECT_GT(hits, 50);  // the rays do meet the surface
    if (std::string(c.name) == "sqrt_domain")
      EXPECT_GT(handed_back, 10);  // and NaN samples do go back
    else
      EXPECT_EQ(handed_back, 0);
  }
}

TEST(MarchWide, AStepBudgetWidensTheStepAsTheOneRayMarchDoes) {
  MarchOptions opt;
  opt.step = 1e-4;
  opt.max_steps = 300;  // fewer than the spans need: counted in budget_exhausted
  int handed_back = 0, hits = 0;
  check_case(cases[1], opt, 8, handed_back, hits);
  EXPECT_GT(hits, 20);
  EXPECT_EQ(handed_back, 0);
}

TEST(MarchWide, SphereRootsAreTheClosedForm) {
  // Rays from (−3, y, z) along +x: the unit sphere's first root at t = 3 − √(1 − y² − z²).
  const expr::Tape tape = expr::compile("x^2 + y^2 + z^2 - 1", SourceLoc{});
  MarchOptions opt;
  opt.step = 0.01;
  opt.tolerance = 1e-10;
  RayQuery queries[max_wide_rays];
  WideRay rays[max_wide_rays];
  const double run[2] = {0, 6};
  double closed_form[max_wide_rays];
  for (int i = 0; i < max_wide_rays; ++i) {
    const double y = 0.11 * i - 0.4, z = 0.05 * i;
    queries[i].field = &tape;
    queries[i].origin = {-3, y, z};
    queries[i].direction = {1, 0, 0};
    rays[i] = WideRay{&queries[i], run, 1};
    closed_form[i] = 3 - std::sqrt(1 - y * y - z * z);
  }
  // A ray past the sphere misses: (−3, 2, 0).
  queries[7].origin = {-3, 2, 0};
  WideResult results[max_wide_rays];
  EvalStats work[max_wide_rays];
  EvalStats* work_of[max_wide_rays];
  for (int i = 0; i < max_wide_rays; ++i) work_of[i] = &work[i];
  march_wide(opt, WideSearch::first, rays, max_wide_rays, results, work_of);
  for (int i = 0; i < 7; ++i) {
    ASSERT_EQ(results[i].outcome, WideOutcome::root) << i;
    EXPECT_LE(results[i].root.t, closed_form[i] + 1e-14) << i;
    EXPECT_GE(results[i].root.t + results[i].root.t_err, closed_form[i] - 1e-14) << i;
    EXPECT_LE(results[i].root.t_err, 1e-10) << i;
  }
  EXPECT_EQ(results[7].outcome, WideOutcome::none);
  EXPECT_EQ(work[7].brackets, 0u);
  EXPECT_EQ(work[7].steps, 600u);  // ⌈6 / 0.01⌉ steps, all of them
}

}  // namespace
}  // namespace zs
