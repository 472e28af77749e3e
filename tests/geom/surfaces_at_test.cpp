// ImplicitObject::surfaces_at (the gradients of n hits in one vector evaluation) against
// surface_at one hit at a time, in every SurfacePoint field and in the counters: bit for bit on a
// polynomial, an SDF of min/max/abs and a cone (whose apex takes the central-difference
// fallback); on a transcendental field within the vector math's few ulps (expr/batch_gradient),
// placed by the identity and by a rotation·scale·translation, for groups of 1 … 8 hits and for
// longer runs (split into eights). Plus the closed form of one case.
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "geom/implicit.h"
#include "math/transform.h"
#include "roots/march.h"

namespace zs {
namespace {

bool same(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b);
}
bool same(const glm::dvec3& a, const glm::dvec3& b) {
  return same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z);
}
bool same(const SurfacePoint& a, const SurfacePoint& b) {
  return same(a.position, b.position) && same(a.normal, b.normal) &&
         same(a.position_error, b.position_error) && a.singular == b.singular &&
         same(a.object_position, b.object_position) && same(a.object_normal, b.object_normal);
}
/// Within `tolerance`: the hit's point exactly (it takes no gradient), the normals to
/// `tolerance`; the error bound to 1e-3 of itself, as it grows with |f| at the hit, a value
/// near 0 that carries the vector math's absolute error (seen: 2e-6 of the bound).
bool close(const SurfacePoint& a, const SurfacePoint& b, double tolerance) {
  if (tolerance == 0) return same(a, b);
  auto near = [&](const glm::dvec3& p, const glm::dvec3& q) {
    return same(p, q) || glm::length(p - q) <= tolerance;
  };
  return same(a.position, b.position) && same(a.object_position, b.object_position) &&
         a.singular == b.singular && near(a.normal, b.normal) &&
         near(a.object_normal, b.object_normal) &&
         (same(a.position_error, b.position_error) ||
          std::abs(a.position_error - b.position_error) <= 1e-3 * std::abs(b.position_error));
}

struct Hit {
  glm::dvec3 o, d;
  Root root;
};

std::shared_ptr<const RootFinder> march() {
  return std::make_shared<MarchBisect>(MarchBisectOptions{1e-2, 1e-12, 100000});
}

/// Rays from random points on a sphere of radius 6 about the object's world box centre towards
/// random points inside the box, with their first hits; plus hand-made hits on special points.
std::vector<Hit> hits(const ImplicitObject& object, uint64_t seed, size_t want) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto [lo, hi] = object.world_box();
  const glm::dvec3 centre = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  std::vector<Hit> out;
  EvalStats stats;
  for (int tries = 0; out.size() < want && tries < 4000; ++tries) {
    glm::dvec3 from(u(rng), u(rng), u(rng));
    if (glm::length(from) < 1e-3) continue;
    from = centre + 6.0 * glm::length(half) * glm::normalize(from);
    const glm::dvec3 to = centre + glm::dvec3(u(rng), u(rng), u(rng)) * half * 0.8;
    const glm::dvec3 d = to - from;  // not normalised: t scales with |d|
    if (auto root = object.first_hit(from, d, 0, 10, stats)) out.push_back({from, d, *root});
  }
  return out;
}

void expect_batches_match(const ImplicitObject& object, std::vector<Hit> all,
                          const std::string& what, double tolerance) {
  SCOPED_TRACE(what);
  ASSERT_GE(all.size(), 24u);
  // The object-space origin hit straight on (∇f = 0 at a cone's apex, a node …) and a NaN root.
  const glm::dvec3 world_origin = glm::dvec3(object.world_from_object() * glm::dvec4(0, 0, 0, 1));
  const glm::dvec3 from = world_origin + glm::dvec3(0, 0, 3);
  all.insert(all.begin() + 3, Hit{from, world_origin - from, Root{1, 0}});
  all.insert(all.begin() + 10, Hit{from, {0, 0, -1}, Root{std::nan(""), 0}});
  std::vector<SurfacePoint> one(all.size());
  EvalStats single;
  for (size_t i = 0; i < all.size(); ++i)
    one[i] = object.surface_at(all[i].o, all[i].d, all[i].root, single);
  std::vector<glm::dvec3> o, d;
  std::vector<Root> roots;
  for (const Hit& h : all) o.push_back(h.o), d.push_back(h.d), roots.push_back(h.root);
  // Every group size, starting at every offset of a few, and the whole list in one call.
  for (int n = 1; n <= static_cast<int>(all.size()); n = n < 8 ? n + 1 : static_cast<int>(all.size())) {
    for (size_t first = 0; first + n <= all.size(); first += (n <= 8 ? 1 : all.size())) {
      std::vector<SurfacePoint> out(n);
      EvalStats batch, reference;
      object.surfaces_at(n, &o[first], &d[first], &roots[first], batch, out.data());
      for (int i = 0; i < n; ++i) {
        object.surface_at(o[first + i], d[first + i], roots[first + i], reference);
        const SurfacePoint& a = out[i];
        const SurfacePoint& b = one[first + i];
        EXPECT_TRUE(close(a, b, tolerance))
            << "n=" << n << " hit " << first + i << ": |Δposition| "
            << glm::length(a.position - b.position) << ", |Δnormal| "
            << glm::length(a.normal - b.normal) << ", error bounds " << a.position_error << " "
            << b.position_error << ", singular " << a.singular << " " << b.singular;
      }
      EXPECT_EQ(batch.gradient_evals, reference.gradient_evals) << "n=" << n;
      EXPECT_EQ(batch.evals, reference.evals) << "n=" << n;
    }
    if (n == static_cast<int>(all.size())) break;
  }
  int singular = 0;
  for (const SurfacePoint& s : one) singular += s.singular;
  EXPECT_GE(singular, 1);  // the NaN root at least; the cone's apex too
}

glm::dmat4 placement() {
  return translation({0.5, -2, 3}) * rotation({1, 2, 0.5}, 37) * scaling({1.5, 0.75, 2});
}

/// Each field with how closely the batch must match: 0, bit for bit (arithmetic, min/max/abs,
/// libm-free); the gyroid's sin, cos and exp are Highway's vector math in the batch (≤ 3 ulp,
/// tests/expr), so its unit normals agree to a few ulps of their components: 1e-13 leaves a
/// margin of ~50 and still catches any wrong partial (an error of order 1).
const struct {
  const char* name;
  const char* equation;
  double tolerance;
} fields[] = {
    {"kummer-like quartic", "x^4 + y^4 + z^4 - 2*(x^2*y^2 + y^2*z^2 + z^2*x^2) + x*y*z - 0.2", 0},
    {"sdf", "min(max(abs(x) - 0.8, max(abs(y) - 0.5, abs(z) - 0.6)), length(x - 0.5, y, z) - 0.5)", 0},
    {"gyroid", "sin(3*x)*cos(3*y) + sin(3*y)*cos(3*z) + sin(3*z)*cos(3*x) + 0.2*exp(-x^2)", 1e-13},
    {"cone", "x^2 + y^2 - z^2", 0},
};

TEST(SurfacesAt, MatchesSurfaceAtOnEveryFieldAndPlacement) {
  uint64_t seed = 1;
  for (const auto& [name, equation, tolerance] : fields) {
    for (bool placed : {false, true}) {
      const ImplicitObject object(name, expr::compile(equation, {}),
                                  Bounds::box({-1, -1, -1}, {1, 1, 1}), march(), "test",
                                  placed ? placement() : glm::dmat4(1.0));
      expect_batches_match(object, hits(object, seed++, 40),
                           std::string(name) + (placed ? " placed" : " identity"), tolerance);
    }
  }
}

TEST(SurfacesAt, MatchesSurfaceAtForAFloatStrategy) {
  // A float strategy's hits carry the width of f's float rounding in their error bound
  // (surface_from); the batch must add it too.
  for (bool placed : {false, true}) {
    ImplicitObject object("quartic", expr::compile(fields[0].equation, {}),
                          Bounds::box({-1, -1, -1}, {1, 1, 1}), march(), "test",
                          placed ? placement() : glm::dmat4(1.0));
    object.precision = Precision::single;
    const std::vector<Hit> all = hits(object, placed ? 7 : 8, 40);
    expect_batches_match(object, all, placed ? "float placed" : "float identity", 0);
    // The band is there: the bound exceeds the double strategy's for the same hits.
    ImplicitObject in_double("quartic", expr::compile(fields[0].equation, {}),
                             Bounds::box({-1, -1, -1}, {1, 1, 1}), march(), "test",
                             placed ? placement() : glm::dmat4(1.0));
    EvalStats stats;
    int wider = 0;
    for (const Hit& h : all)
      wider += object.surface_at(h.o, h.d, h.root, stats).position_error >
               in_double.surface_at(h.o, h.d, h.root, stats).position_error;
    EXPECT_GT(wider, static_cast<int>(all.size()) / 2);
  }
}

TEST(SurfacesAt, SphereNormalsAreTheRadii) {
  // Independent of surface_at: on the unit sphere the normal at p is p, and the hit is on it.
  const ImplicitObject sphere("sphere", expr::compile("x^2 + y^2 + z^2 - 1", {}),
                              Bounds::sphere(1.5), march(), "test");
  const std::vector<Hit> all = hits(sphere, 99, 8);
  ASSERT_EQ(all.size(), 8u);
  std::vector<glm::dvec3> o, d;
  std::vector<Root> roots;
  for (const Hit& h : all) o.push_back(h.o), d.push_back(h.d), roots.push_back(h.root);
  SurfacePoint out[8];
  EvalStats stats;
  sphere.surfaces_at(8, o.data(), d.data(), roots.data(), stats, out);
  EXPECT_EQ(stats.gradient_evals, 8u);
  for (const SurfacePoint& s : out) {
    EXPECT_NEAR(glm::length(s.position), 1, 1e-9);
    EXPECT_NEAR(glm::distance(s.normal, glm::normalize(s.position)), 0, 1e-9);
    EXPECT_FALSE(s.singular);
  }
}

}  // namespace
}  // namespace zs
