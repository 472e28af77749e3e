// Interval culling of empty space (geom/bricks): the brick classification against a sphere's
// geometry, the DDA's runs against the bricks a ray's points fall in, and first_hit / occluded
// with culling on against the same object with culling off, for strategies of each family.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "expr/expr.h"
#include "geom/bricks.h"
#include "geom/implicit.h"
#include "roots/root_finder.h"

#include "../support/random.h"

namespace zs {
namespace {

using testing_support::Random;

/// The squared distances from the origin to the nearest and the farthest point of brick
/// [a, b]: per axis the nearest coordinate is 0 when the brick straddles it, else the end
/// nearer 0; the farthest is the end farther from 0.
std::pair<double, double> distance2_range(const glm::dvec3& a, const glm::dvec3& b) {
  double near = 0, far = 0;
  for (int i = 0; i < 3; ++i) {
    const double n = (a[i] <= 0 && b[i] >= 0) ? 0 : std::min(std::abs(a[i]), std::abs(b[i]));
    const double f = std::max(std::abs(a[i]), std::abs(b[i]));
    near += n * n;
    far += f * f;
  }
  return {near, far};
}

TEST(BrickGrid, SphereKeepsExactlyTheBricksItCrosses) {
  // The unit sphere in [−1.3, 1.7]³ (off-centre, so no brick face sits on a symmetry plane): a
  // brick holds a point of the sphere iff its nearest point is inside the ball and its farthest
  // outside. x² + y² + z² is separable, so interval arithmetic bounds it exactly up to
  // rounding: every other brick must be proven empty, not just allowed to be.
  const expr::Tape field = expr::compile("x^2 + y^2 + z^2 - 1", {});
  const glm::dvec3 lo(-1.3), hi(1.7);
  for (int res : {4, 16, 32}) {
    const BrickGrid grid(field, lo, hi, res);
    size_t crossing = 0, kept_crossing = 0, inside = 0, outside = 0, empty_inside = 0, empty_outside = 0;
    for (int k = 0; k < res; ++k)
      for (int j = 0; j < res; ++j)
        for (int i = 0; i < res; ++i) {
          const auto [near, far] = distance2_range(grid.corner(i, j, k), grid.corner(i + 1, j + 1, k + 1));
          if (std::abs(near - 1) < 1e-12 || std::abs(far - 1) < 1e-12) continue;  // tangent
          const bool occupied = grid.occupied(i, j, k);
          if (near < 1 && far > 1) {
            ++crossing;
            kept_crossing += occupied;
          } else if (far < 1) {
            ++inside;
            empty_inside += !occupied;
          } else {
            ++outside;
            empty_outside += !occupied;
          }
        }
    EXPECT_EQ(kept_crossing, crossing) << res;  // never a brick the surface crosses
    EXPECT_EQ(empty_inside, inside) << res;
    EXPECT_EQ(empty_outside, outside) << res;
    EXPECT_GT(crossing, 0u);
    EXPECT_EQ(grid.occupied_count(), crossing) << res;
    if (res >= 16) {
      EXPECT_GT(inside, 0u);  // the test sees both kinds of empty brick
      // The octree skips the children of empty bricks: fewer evaluations than bricks.
      EXPECT_LT(grid.evaluations(), static_cast<size_t>(res) * res * res) << res;
    }
  }
}

TEST(BrickGrid, ItsNodesAreThoseHoldingAnOccupiedBrick) {
  // The 2 × 2 × 2 nodes the lights' spans of a view's coarse frames project: node (i, j, k)
  // is listed, in index order, exactly when one of its eight bricks is occupied.
  const expr::Tape field = expr::compile("x^2 + y^2 + z^2 - 1", {});
  for (int res : {1, 2, 16, 32}) {
    const BrickGrid grid(field, glm::dvec3(-1.3), glm::dvec3(1.7), res);
    const int n = grid.node_resolution();
    EXPECT_EQ(n, std::max(1, res / 2));
    std::vector<uint32_t> want;
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          bool held = false;
          for (int c = 0; c < 8; ++c) {
            const int bi = 2 * i + (c & 1), bj = 2 * j + (c >> 1 & 1), bk = 2 * k + (c >> 2 & 1);
            if (bi < res && bj < res && bk < res) held = held || grid.occupied(bi, bj, bk);
          }
          if (held) want.push_back(static_cast<uint32_t>((k * n + j) * n + i));
        }
    EXPECT_EQ(grid.occupied_nodes(), want) << res;
    EXPECT_FALSE(want.empty());
    if (res >= 16) {
      EXPECT_LT(want.size(), grid.occupied_count());  // fewer nodes than bricks
    }
  }
}

TEST(BrickGrid, UndefinedFieldKeepsItsBricks) {
  // sqrt(x) − 2 is undefined for x < 0 and positive-or-NaN there; a brick that may be undefined
  // claims no sign. For x ∈ [0, 1] it is < 0 everywhere: proven empty.
  const expr::Tape field = expr::compile("sqrt(x) - 2", {});
  const BrickGrid grid(field, glm::dvec3(-1), glm::dvec3(1), 2);
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j) {
      EXPECT_TRUE(grid.occupied(0, j, k));
      EXPECT_FALSE(grid.occupied(1, j, k));
    }
}

TEST(BrickGrid, RejectsResolutionsThatAreNotPowersOfTwo) {
  const expr::Tape field = expr::compile("x", {});
  EXPECT_THROW(BrickGrid(field, glm::dvec3(-1), glm::dvec3(1), 12), Error);
  EXPECT_THROW(BrickGrid(field, glm::dvec3(-1), glm::dvec3(1), 0), Error);
}

// A flat box (one axis of zero width) seen along that axis: the walk neither casts an
// out-of-range coordinate nor loses its pad on the other axes; its runs still reach the
// surface x = 0.25 crossing the box (at t = 1.25).
TEST(BrickGrid, AFlatBoxIsWalkedSafely) {
  const expr::Tape field = expr::compile("x - 0.25", {});
  const BrickGrid grid(field, glm::dvec3(-1, -1, 0), glm::dvec3(1, 1, 0), 8);
  int runs = 0;
  grid.for_each_run(glm::dvec3(-1, 0.1, 0), glm::dvec3(1, 0, 0), 0, 2, [&](double a, double b) {
    ++runs;
    EXPECT_LE(a, 1.25);
    EXPECT_GE(b, 1.25);
    return true;
  });
  EXPECT_EQ(runs, 1);
}

TEST(BrickGrid, OnByDefaultOnlyForUniformMarchersInDouble) {
  EXPECT_EQ(automatic_brick_resolution(find_strategy("march-bisect"), Precision::double_), 64);
  EXPECT_EQ(automatic_brick_resolution(find_strategy("march-bisect"), Precision::single), 0);
  EXPECT_EQ(automatic_brick_resolution(find_strategy("sturm"), Precision::double_), 0);
  EXPECT_EQ(automatic_brick_resolution(find_strategy("sphere-trace"), Precision::double_), 0);
}

TEST(BrickGrid, CoarserForLongEquationsWithinTheClassificationBudget) {
  const StrategyInfo* march = find_strategy("march-bisect");
  // The largest res with 8/7·res³·instructions ≤ the budget (1.5e8), none below 8³.
  EXPECT_EQ(automatic_brick_resolution(march, Precision::double_, 148), 64);   // 4.5e7
  EXPECT_EQ(automatic_brick_resolution(march, Precision::double_, 500), 64);   // 1.50e8
  EXPECT_EQ(automatic_brick_resolution(march, Precision::double_, 600), 32);   // 64³: 1.8e8
  EXPECT_EQ(automatic_brick_resolution(march, Precision::double_, 5000), 16);  // 32³: 1.9e8
  EXPECT_EQ(automatic_brick_resolution(march, Precision::double_, 250000), 8);
  EXPECT_EQ(automatic_brick_resolution(march, Precision::double_, 300000), 0);  // 8³: 1.76e8
}

/// The brick index of p, or false when p is within `margin` (in bricks) of a face or outside.
bool brick_of(const BrickGrid& grid, const glm::dvec3& lo, const glm::dvec3& hi,
              const glm::dvec3& p, double margin, int* cell) {
  for (int a = 0; a < 3; ++a) {
    const double x = (p[a] - lo[a]) / (hi[a] - lo[a]) * grid.resolution();
    const double f = std::floor(x);
    if (f < 0 || f >= grid.resolution() || x - f < margin || f + 1 - x < margin) return false;
    cell[a] = static_cast<int>(f);
  }
  return true;
}

class BrickWalk : public ::testing::TestWithParam<int> {};

TEST_P(BrickWalk, RunsCoverTheOccupiedBricksAlongARayInOrder) {
  // A torus: its hole leaves runs with gaps between them along most rays. At 64³ the walk
  // crosses empty octree nodes of up to 8³ bricks in one step.
  const expr::Tape field = expr::compile("(x^2 + y^2 + z^2 + 0.8^2 - 0.3^2)^2 - 4*0.8^2*(x^2 + y^2)", {});
  const glm::dvec3 lo(-1.2, -1.2, -0.5), hi(1.2, 1.2, 0.5);
  const BrickGrid grid(field, lo, hi, GetParam());
  int largest_node = 0;
  for (int k = 0; k < grid.resolution(); ++k)
    for (int j = 0; j < grid.resolution(); ++j)
      for (int i = 0; i < grid.resolution(); ++i) {
        const int size = grid.empty_node_size(i, j, k);
        EXPECT_EQ(size == 0, grid.occupied(i, j, k));
        largest_node = std::max(largest_node, size);
      }
  EXPECT_GE(largest_node, GetParam() / 8);
  Random random(7);
  const Bounds box = Bounds::box(lo, hi);
  int multi_run_rays = 0, rays = 0;
  for (int n = 0; n < 400; ++n) {
    const glm::dvec3 target(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-0.4, 0.4));
    const glm::dvec3 d = random.direction() * random.uniform(0.5, 2);
    const glm::dvec3 o = target - 3.0 * d;
    auto span = box.clip(o, d, 0, 100);
    if (!span) continue;
    ++rays;
    std::vector<std::pair<double, double>> runs;
    grid.for_each_run(o, d, span->first, span->second, [&](double a, double b) {
      runs.emplace_back(a, b);
      return false;
    });
    multi_run_rays += runs.size() > 1;
    for (size_t r = 0; r < runs.size(); ++r) {
      EXPECT_LE(runs[r].first, runs[r].second);
      EXPECT_GE(runs[r].first, span->first);
      EXPECT_LE(runs[r].second, span->second);
      if (r > 0) {
        EXPECT_LT(runs[r - 1].second, runs[r].first);  // ordered, disjoint
      }
    }
    // Dense samples: a point well inside an occupied brick lies in a run, one well inside an
    // empty brick in none.
    for (int s = 0; s <= 2000; ++s) {
      const double t = span->first + (span->second - span->first) * s / 2000.0;
      int c[3];
      if (!brick_of(grid, lo, hi, o + t * d, 1e-3, c)) continue;
      const bool in_run = std::any_of(runs.begin(), runs.end(),
                                      [&](const auto& r) { return r.first <= t && t <= r.second; });
      EXPECT_EQ(in_run, grid.occupied(c[0], c[1], c[2])) << "ray " << n << " t " << t;
    }
  }
  EXPECT_GT(rays, 300);
  EXPECT_GT(multi_run_rays, 20);
}

INSTANTIATE_TEST_SUITE_P(Resolutions, BrickWalk, ::testing::Values(16, 64));

TEST(BrickGrid, StopsAtTheFirstRunThatAsksTo) {
  const expr::Tape field = expr::compile("(x^2 + y^2 + z^2 + 0.8^2 - 0.3^2)^2 - 4*0.8^2*(x^2 + y^2)", {});
  const BrickGrid grid(field, glm::dvec3(-1.2, -1.2, -0.5), glm::dvec3(1.2, 1.2, 0.5), 16);
  int calls = 0;
  // Along the x axis: through the tube at x < 0, the hole, the tube at x > 0.
  EXPECT_TRUE(grid.for_each_run({-2, 0.01, 0.01}, {1, 0, 0}, 0.8, 3.2, [&](double, double) {
    ++calls;
    return true;
  }));
  EXPECT_EQ(calls, 1);
  calls = 0;
  EXPECT_FALSE(grid.for_each_run({-2, 0.01, 0.01}, {1, 0, 0}, 0.8, 3.2, [&](double, double) {
    ++calls;
    return false;
  }));
  EXPECT_EQ(calls, 2);
}

/// The object with strategy `name` at its default options (as scene.cpp builds it).
std::unique_ptr<ImplicitObject> make_object(const std::string& name, const std::string& equation,
                                            const Bounds& bounds,
                                            const std::map<std::string, double>& given = {}) {
  const StrategyInfo* info = find_strategy(name);
  EXPECT_NE(info, nullptr) << name;
  const expr::Tape field = expr::compile(equation, {});
  StrategyContext context;
  context.bounds_diagonal = bounds.diagonal();
  context.box_lo = bounds.lo;
  context.box_hi = bounds.hi;
  context.field = &field;
  std::vector<std::string> warnings;
  context.warnings = &warnings;
  std::shared_ptr<const RootFinder> finder = info->create(info->resolve(given, context), context);
  auto object = std::make_unique<ImplicitObject>(name, field, bounds, std::move(finder), name);
  object->strategy = info;
  return object;
}

struct Case {
  const char* strategy;
  const char* equation;
  Bounds bounds;
  std::map<std::string, double> options;
  double tolerance;  ///< on |t_on − t_off|: twice the strategy's root tolerance, or its epsilon
};

TEST(ImplicitObject, BricksChangeNoHitAndNoRootBeyondTheTolerance) {
  // Fields whose interval bounds are tight: a separable quartic (a rounded cube, hollow to the
  // bricks, so rays see a run where they enter and one where they leave), a torus through
  // sqrt, a rounded box's distance.
  const char* quartic = "x^4 + y^4 + z^4 - 0.4";
  const char* torus = "(sqrt(x^2 + y^2) - 0.8)^2 + z^2 - 0.3^2";
  const char* box = "length(max(abs(x) - 0.5, 0), max(abs(y) - 0.4, 0), max(abs(z) - 0.3, 0)) - 0.1";
  const Bounds torus_bounds = Bounds::box({-1.2, -1.2, -0.5}, {1.2, 1.2, 0.5});
  const Bounds box_bounds = Bounds::box({-1, -1, -1}, {1, 1, 1});
  const std::vector<Case> cases = {
      {"sturm", quartic, box_bounds, {}, 1e-7},
      {"descartes", quartic, box_bounds, {}, 1e-7},
      {"closed-form", quartic, box_bounds, {}, 1e-7},
      {"interval", quartic, box_bounds, {}, 1e-7},
      {"interval", torus, torus_bounds, {}, 1e-7},
      {"march-bisect", torus, torus_bounds, {}, 1e-7},
      {"march-bisect", box, box_bounds, {}, 1e-7},
      {"sphere-trace", box, box_bounds, {{"lipschitz", 1}}, 1e-5},
      {"adaptive-march", box, box_bounds, {}, 1e-7},
  };
  for (const Case& c : cases) {
    auto off = make_object(c.strategy, c.equation, c.bounds, c.options);
    auto on = make_object(c.strategy, c.equation, c.bounds, c.options);
    on->set_bricks(16);
    ASSERT_NE(on->bricks(), nullptr);
    ASSERT_LT(on->bricks()->occupied_count(), 16u * 16 * 16 / 2) << c.strategy;
    Random random(11);
    EvalStats stats_off, stats_on;
    int hits = 0, blocked = 0;
    for (int n = 0; n < 1500; ++n) {
      const glm::dvec3 target(random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-0.5, 0.5));
      const glm::dvec3 d = random.direction();
      const glm::dvec3 o = target - 4.0 * d;
      const auto a = off->first_hit(o, d, 0, 100, stats_off);
      const auto b = on->first_hit(o, d, 0, 100, stats_on);
      ASSERT_EQ(a.has_value(), b.has_value()) << c.strategy << " " << c.equation << " ray " << n;
      if (a) {
        ++hits;
        EXPECT_NEAR(a->t, b->t, c.tolerance) << c.strategy << " ray " << n;
      }
      // A shadow ray toward the target's far side, from inside the bounds.
      const bool sa = off->occluded(target, d, 1e-3, 1.5, stats_off);
      const bool sb = on->occluded(target, d, 1e-3, 1.5, stats_on);
      EXPECT_EQ(sa, sb) << c.strategy << " shadow ray " << n;
      blocked += sa;
    }
    EXPECT_GT(hits, 200) << c.strategy;
    EXPECT_GT(blocked, 100) << c.strategy;
    // Culling pays in what the strategy evaluates: never more in total (runs of rays that
    // miss are skipped whole).
    EXPECT_LE(stats_on.evals + stats_on.refine_iterations, stats_off.evals + stats_off.refine_iterations + hits)
        << c.strategy;
  }
}

}  // namespace
}  // namespace zs
