// Re-intersection (pbrt-v4's shapes_test idea): a ray spawned from a hit, moved off the surface
// by its error bound, must not find the same surface again at once — for every registered
// strategy that serves the surface, built through the registry as a scene builds it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "expr/expr.h"
#include "geom/implicit.h"
#include "roots/root_finder.h"

#include "../support/random.h"

namespace zs {
namespace {

/// render/phong's offset_distance, copied: zs_geom_tests links the geom module only. Keep the
/// two in step (or move the function into geom and call it from both).
double offset_distance(const glm::dvec3& p, const glm::dvec3& n, double position_error) {
  // Rounding to float (as Embree stores origins) moves x by |x|·2^-24; 2^-23 leaves a factor 2.
  constexpr double float_ulp = 1.0 / (1 << 23);
  double d = 0;
  for (int i = 0; i < 3; ++i) d += std::abs(n[i]) * (position_error + std::abs(p[i]) * float_ulp);
  return d + std::numeric_limits<float>::min();
}

using testing_support::Random;

struct Surface {
  const char* name;
  const char* equation;
  Bounds bounds;
  bool convex;  ///< a ray leaving the outside of a convex surface can never meet it again
  /// A bound on |∇f| inside the bounds, given to the strategies that take one (the "lipschitz"
  /// of the sphere tracers, lipschitz-bisect's "max_gradient") — their documented usage: their
  /// defaults are for distance fields (1.1) or an estimate over the bounds box (whose corners
  /// lie far outside a bounds sphere), which leave holes or exhaust the step budget.
  double gradient_bound;
  int rays = 250;  ///< primary rays per strategy
};

/// The object with strategy `info` at its default options, set up as scene.cpp's make_finder
/// does it.
std::unique_ptr<ImplicitObject> make_object(const StrategyInfo& info, const Surface& surface,
                                            const expr::Tape& field, Precision precision) {
  std::vector<std::string> warnings;
  StrategyContext context;
  context.bounds_diagonal = surface.bounds.diagonal();
  context.box_lo = surface.bounds.lo;
  context.box_hi = surface.bounds.hi;
  context.field = &field;
  context.precision = precision;
  context.warnings = &warnings;
  std::map<std::string, double> given;
  for (const char* option : {"lipschitz", "max_gradient"})
    if (info.find_option(option)) given[option] = surface.gradient_bound;
  const StrategyOptions options = info.resolve(given, context);
  std::shared_ptr<const RootFinder> finder = info.create(options, context);
  auto object = std::make_unique<ImplicitObject>(surface.name, field, surface.bounds,
                                                 std::move(finder), info.name);
  object->precision = precision;  // as scene.cpp sets it: the error bound depends on it
  return object;
}

/// An orthonormal u, v completing n (Duff et al. 2017, "Building an orthonormal basis,
/// revisited").
void basis(const glm::dvec3& n, glm::dvec3& u, glm::dvec3& v) {
  const double sign = std::copysign(1.0, n.z);
  const double a = -1 / (sign + n.z);
  const double b = n.x * n.y * a;
  u = {1 + sign * n.x * n.x * a, sign * b, -sign * n.x};
  v = {b, sign + n.y * n.y * a, -n.y};
}

struct Counts {
  int hits = 0;        ///< primary rays that hit
  int spawned = 0;     ///< secondary rays fired
  int rehits = 0;      ///< first_hit closer than the threshold (or at all, convex)
  int occluded = 0;    ///< occluded() within the threshold
  int wrong_side = 0;  ///< f(spawn) without the sign of f where the ray entered
  double closest = std::numeric_limits<double>::infinity();  ///< nearest re-hit distance
};

/// Fires `surface.rays` rays from outside the bounds at the surface; from each hit, moved off
/// the surface on the incoming side, fires secondary rays into that hemisphere (along the
/// normal, three random, two grazing at 5° above the tangent plane).
Counts fire(const ImplicitObject& object, const Surface& surface, uint64_t seed) {
  const expr::Tape& f = object.field();
  const double radius = surface.bounds.diagonal() / 2;  // the bounds sphere's radius
  const double diag = surface.bounds.diagonal();
  const double grazing = 5 * M_PI / 180;
  Random random(seed);
  Counts counts;
  EvalStats stats;
  for (int i = 0; i < surface.rays; ++i) {
    // From a point 2 radii out towards a point inside the bounds (most rays hit).
    const glm::dvec3 origin = 2 * radius * random.direction();
    const glm::dvec3 target = 0.6 * radius * random.uniform() * random.direction();
    const glm::dvec3 d = glm::normalize(target - origin);
    const auto root =
        object.first_hit(origin, d, 0, std::numeric_limits<double>::infinity(), stats);
    if (!root) continue;
    ++counts.hits;
    const SurfacePoint s = object.surface_at(origin, d, *root, stats);
    const glm::dvec3 n = glm::dot(s.normal, d) < 0 ? s.normal : -s.normal;  // facing the ray
    const glm::dvec3 spawn = s.position + offset_distance(s.position, n, s.position_error) * n;

    // The side the ray came from: f where it entered the bounds (the surface may extend past
    // the bounds, so not necessarily f at the origin).
    const auto span = surface.bounds.clip(origin, d, 0, std::numeric_limits<double>::infinity());
    const glm::dvec3 entry = origin + span->first * d;
    const double f_entry = f.eval<double>(entry.x, entry.y, entry.z);
    const double f_spawn = f.eval<double>(spawn.x, spawn.y, spawn.z);
    if (f_spawn == 0 || (f_spawn < 0) != (f_entry < 0)) ++counts.wrong_side;

    glm::dvec3 u, v;
    basis(n, u, v);
    std::vector<glm::dvec3> directions = {n};
    for (int k = 0; k < 3; ++k) {
      const double cos_theta = random.uniform(0.05, 1), phi = random.uniform(0, 2 * M_PI);
      const double sin_theta = std::sqrt(1 - cos_theta * cos_theta);
      directions.push_back(cos_theta * n + sin_theta * (std::cos(phi) * u + std::sin(phi) * v));
    }
    for (int k = 0; k < 2; ++k) {
      const double phi = random.uniform(0, 2 * M_PI);
      directions.push_back(std::sin(grazing) * n +
                           std::cos(grazing) * (std::cos(phi) * u + std::sin(phi) * v));
    }
    // Closer than this is the same surface point again: ten times its error bound, plus a
    // millionth of the object for the distance a strategy's own tolerance may add.
    const double threshold = 10 * s.position_error + 1e-6 * diag;
    for (const glm::dvec3& w : directions) {
      ++counts.spawned;
      const auto again =
          object.first_hit(spawn, w, 0, std::numeric_limits<double>::infinity(), stats);
      if (again && (surface.convex || again->t < threshold)) {
        ++counts.rehits;
        counts.closest = std::min(counts.closest, again->t);
      }
      if (object.occluded(spawn, w, 0, threshold, stats)) ++counts.occluded;
    }
  }
  return counts;
}

/// Every strategy that serves the surface, in `precision`; returns how many served.
int check_surface(const Surface& surface, Precision precision = Precision::double_) {
  const expr::Tape field = expr::compile(surface.equation, SourceLoc{"reintersection", 1, 1});
  std::ostringstream report;
  report << surface.name << " in " << to_string(precision)
         << ", per strategy: hits / secondary rays / re-hits / "
         << "occluded within the threshold / spawn on the wrong side (nearest re-hit)\n";
  int failures = 0, served = 0;
  for (const StrategyInfo& info : strategies()) {
    if (!info.cannot_serve(field).empty()) continue;
    ++served;
    const auto object = make_object(info, surface, field, precision);
    const Counts c = fire(*object, surface, 20240611);
    report << "  " << info.name << ": " << c.hits << " / " << c.spawned << " / " << c.rehits
           << " / " << c.occluded << " / " << c.wrong_side;
    if (c.rehits) report << " (" << c.closest << ")";
    report << "\n";
    failures += c.rehits + c.occluded + c.wrong_side;
    // Not vacuous: most rays are aimed inside the surface (sphere tracing on the Kummer
    // surface uses up its 1000 default steps on about half of them).
    EXPECT_GE(c.hits, surface.rays / 5) << info.name << " on " << surface.name;
  }
  EXPECT_EQ(failures, 0) << report.str();
  return served;
}

int every_strategy() { return static_cast<int>(strategies().size()); }

// |∇f| = 2r ≤ 3 in the bounds.
const Surface sphere{"sphere", "x^2 + y^2 + z^2 - 1", Bounds::sphere(1.5), true, 3};

// The signed distance: |∇f| = 1, sphere tracing's home ground — its hits converge far below
// epsilon, so a spawned ray starts inside the ε-band unless the hit's error bound covers it.
const Surface sphere_sdf{"sphere-sdf", "length(x, y, z) - 1", Bounds::sphere(1.5), true, 1};

// R = 1, r = 0.3: f = (|p|² + R² − r²)² − 4R²(x² + y²). With a = 4(|p|² + 0.91),
// ∇f = ((a − 8)x, (a − 8)y, a·z), so |∇f| ≤ max(|a − 8|, a)·|p| ≤ 12.64 · 1.5 ≈ 18.96.
const Surface torus{"torus", "(x^2 + y^2 + z^2 + 0.91)^2 - 4*(x^2 + y^2)", Bounds::sphere(1.5),
                    false, 19};

// μ = 1.14, λ = (3μ² − 1)/(3 − μ²): the Kummer quartic with 16 real nodes. |∇f| peaks on the
// bounds sphere at ≈ 108.5 (2·10⁵ samples of the ball, half on its boundary); 120 leaves 10%.
// (An analytic bound, 4|r² − μ²|·r + λ(|A||∇B| + |B||∇A|) with A, B the two quadratic factors,
// gives ≈ 411 — valid too, but sphere tracing then needs 4× the steps.)
const Surface kummer{"kummer",
                     "(x^2 + y^2 + z^2 - 1.2996)^2 - ((3*1.2996 - 1)/(3 - 1.2996))"
                     "*(1 - z - sqrt(2)*x)*(1 - z + sqrt(2)*x)"
                     "*(1 + z + sqrt(2)*y)*(1 + z - sqrt(2)*y)",
                     Bounds::sphere(2.2), false, 120};

TEST(Reintersection, UnitSphere) { EXPECT_EQ(check_surface(sphere), every_strategy()); }
TEST(Reintersection, UnitSphereDistanceField) { EXPECT_GT(check_surface(sphere_sdf), 0); }
TEST(Reintersection, Torus) { EXPECT_EQ(check_surface(torus), every_strategy()); }
TEST(Reintersection, KummerQuartic) { EXPECT_EQ(check_surface(kummer), every_strategy()); }

// The same in float. These once failed: the rounding of float g near the surface — a few float
// ulps of f's largest terms, e.g. (|p|² + 0.91)² ≈ 4–9 on the torus, over |∇f| — exceeds t_err
// when t_err is the float bracket (~2 ulps of t: march-*, adaptive-march, interval), so hits
// lay past the surface in double and spawned rays re-hit at t = 0. Float hits now carry that
// evaluation error in their offset (ImplicitObject::surface_at adds the width of f over the
// hit point in float interval arithmetic), and these run and must pass like the double ones.
TEST(Reintersection, UnitSphereInFloat) { check_surface(sphere, Precision::single); }
TEST(Reintersection, UnitSphereDistanceFieldInFloat) {
  check_surface(sphere_sdf, Precision::single);
}
TEST(Reintersection, TorusInFloat) { check_surface(torus, Precision::single); }
TEST(Reintersection, KummerQuarticInFloat) { check_surface(kummer, Precision::single); }

}  // namespace
}  // namespace zs
