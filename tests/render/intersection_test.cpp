// Whole-pipeline intersection (scene file → Embree user geometry → march-bisect → film depth)
// against independent references: the closed-form ray–sphere quadratic, and for the torus a
// dense long-double march of its exact distance function refined by bisection on the quartic.
#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "render/integrator.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace zs {
namespace {

constexpr int kSize = 64;
constexpr double kStep = 0.01;  // march-bisect step in the scenes below

Scene scene_from(const std::string& text) {
  return build_scene(parse_scene_text(text, "test.toml"));
}

/// The primary ray through the centre of pixel (i, j), written out from docs/architecture.md §4
/// rather than taken from render/camera.
void camera_ray(glm::dvec3 eye, glm::dvec3 target, double fov_degrees, int i, int j,
                glm::dvec3& d, int W = kSize, int H = kSize) {
  const glm::dvec3 w = glm::normalize(eye - target);
  const glm::dvec3 u = glm::normalize(glm::cross(glm::dvec3(0, 1, 0), w));
  const glm::dvec3 v = glm::cross(w, u);
  const double tan_half = std::tan(fov_degrees * M_PI / 360);
  const double fx = (2 * (i + 0.5) / W - 1) * tan_half * W / H;
  const double fy = (1 - 2 * (j + 0.5) / H) * tan_half;
  d = glm::normalize(fx * u + fy * v - w);
}

struct MaskComparison {
  int hits = 0, excluded = 0, mismatches = 0, depth_errors = 0;
};

TEST(Intersection, SphereMatchesClosedFormQuadratic) {
  const Scene scene = scene_from(R"toml(
[render]
width = 80
height = 48
samples = 1
[camera]
eye = [0.3, 0.2, 4]
target = [0, 0, 0]
fov = 45
[[object]]
equation = "x^2 + y^2 + z^2 - 1"
bounds = { sphere = 1.25 }
strategy = { name = "march-bisect", step = 0.01, tolerance = 1e-10 }
)toml");
  // A wide image (80 × 48): an inverted aspect ratio (H/W) or one applied to the wrong axis moves
  // the silhouette by several pixels.
  constexpr int W = 80, H = 48;
  const RenderResult result = render(scene);
  const glm::dvec3 eye(0.3, 0.2, 4);
  MaskComparison c;
  for (int j = 0; j < H; ++j) {
    for (int i = 0; i < W; ++i) {
      glm::dvec3 d;
      camera_ray(eye, {0, 0, 0}, 45, i, j, d, W, H);
      // |eye + t d|² = 1 with unit d: t² + 2(eye·d)t + |eye|² − 1 = 0.
      const double b = glm::dot(eye, d);
      const double distance_to_centre = glm::length(eye - b * d);
      const double disc = b * b - (glm::dot(eye, eye) - 1);
      const bool hit = disc >= 0;
      // A ray whose chord is shorter than a step may fall between two samples.
      if (std::abs(distance_to_centre - 1) < kStep) {
        ++c.excluded;
        continue;
      }
      const double depth = result.film.depth(i, j);
      if (hit != std::isfinite(depth)) {
        ++c.mismatches;
        continue;
      }
      if (!hit) continue;
      ++c.hits;
      const double t = -b - std::sqrt(disc);
      if (std::abs(depth - t) > 1e-5) ++c.depth_errors;
    }
  }
  EXPECT_EQ(c.mismatches, 0);
  EXPECT_EQ(c.depth_errors, 0);
  EXPECT_GT(c.hits, 600);             // the sphere covers a good part of the image (≈ π·15²)
  EXPECT_LT(c.excluded, W * H / 20);  // and the exclusion band is thin
}

// Torus about the z axis, major radius R, tube radius r.
constexpr long double kR = 1.0L, kr = 0.35L;

long double torus_quartic(long double x, long double y, long double z) {
  const long double s = x * x + y * y + z * z + kR * kR - kr * kr;
  return s * s - 4 * kR * kR * (x * x + y * y);
}

long double torus_distance(long double x, long double y, long double z) {
  const long double q = std::sqrt(x * x + y * y) - kR;
  return std::sqrt(q * q + z * z) - kr;
}

/// First hit by dense sampling of the exact distance (step 1e-3, far below the strategy's
/// 1e-2) and bisection of the quartic; `near_tangent` when the ray's distance to the surface has
/// a local minimum within ±kStep, i.e. it grazes the tube or only just enters it.
struct TorusReference {
  bool hit = false;
  bool near_tangent = false;
  long double t = 0;
};

TorusReference torus_reference(const glm::dvec3& eye, const glm::dvec3& d) {
  TorusReference ref;
  constexpr long double h = 1e-3L, t_max = 10;
  auto at = [&](long double t, long double (*f)(long double, long double, long double)) {
    return f(eye.x + t * d.x, eye.y + t * d.y, eye.z + t * d.z);
  };
  long double previous = at(0, torus_distance), before = previous + 1;
  for (long double t = h; t < t_max; t += h) {
    const long double s = at(t, torus_distance);
    if (previous < before && previous < s && std::abs(previous) < kStep) ref.near_tangent = true;
    if (!ref.hit && previous > 0 && s <= 0) {
      long double a = t - h, b = t;
      for (int k = 0; k < 80; ++k) {
        const long double m = 0.5L * (a + b);
        (at(m, torus_quartic) > 0 ? a : b) = m;
      }
      ref.hit = true;
      ref.t = a;
    }
    before = previous;
    previous = s;
    if (ref.hit && s > 0.5L) break;  // past the tube: nothing more can graze before the hit
  }
  return ref;
}

TEST(Intersection, TorusMatchesDenseLongDoubleReference) {
  const Scene scene = scene_from(R"toml(
[render]
width = 64
height = 64
samples = 1
[camera]
eye = [0, -2.6, 2.2]
target = [0, 0, 0]
fov = 50
[[object]]
equation = "(x^2 + y^2 + z^2 + R^2 - r^2)^2 - 4*R^2*(x^2 + y^2)"
params = { R = 1, r = 0.35 }
bounds = { box = [[-1.4, -1.4, -0.4], [1.4, 1.4, 0.4]] }
strategy = { name = "march-bisect", step = 0.01, tolerance = 1e-10 }
)toml");
  const RenderResult result = render(scene);
  const glm::dvec3 eye(0, -2.6, 2.2);
  MaskComparison c;
  for (int j = 0; j < kSize; ++j) {
    for (int i = 0; i < kSize; ++i) {
      glm::dvec3 d;
      camera_ray(eye, {0, 0, 0}, 50, i, j, d);
      const TorusReference ref = torus_reference(eye, d);
      if (ref.near_tangent) {
        ++c.excluded;
        continue;
      }
      const double depth = result.film.depth(i, j);
      if (ref.hit != std::isfinite(depth)) {
        ++c.mismatches;
        ADD_FAILURE() << "pixel " << i << "," << j << ": reference " << ref.hit << ", film " << depth;
        continue;
      }
      if (!ref.hit) continue;
      ++c.hits;
      if (std::abs(depth - static_cast<double>(ref.t)) > 1e-5) ++c.depth_errors;
    }
  }
  EXPECT_EQ(c.mismatches, 0);
  EXPECT_EQ(c.depth_errors, 0);
  EXPECT_GT(c.hits, 800);
  EXPECT_LT(c.excluded, kSize * kSize / 10);
}

}  // namespace
}  // namespace zs
