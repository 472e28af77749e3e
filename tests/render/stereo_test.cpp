// Stereo (render/stereo, Camera's eye offset): the two eyes are parallel cameras with off-axis
// frusta — a point on the convergence plane lands on the same pixel in both, a nearer point
// has the crossed disparity the frustum geometry gives, and no point has vertical disparity
// (no toe-in keystone). Then the pair and anaglyph films are made of the two views.
#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "render/stereo.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace zs {
namespace {

constexpr int W = 96, H = 72;
constexpr double fov = 30, separation = 0.5, convergence = 6;

CameraDesc stereo_desc() {
  CameraDesc c;
  c.eye = {0, 0, 6};
  c.target = {0, 0, 0};
  c.fov = fov;
  c.stereo = CameraDesc::Stereo{separation, convergence, false, {}};
  return c;
}

/// Where eye `e` (offset along u = +x) sees a point p = (X, Y, 6 − Z) at depth Z: on its image
/// plane at unit depth the ray through the point is ((X − e)/Z, Y/Z), and its window is shifted
/// by e/D so that the convergence plane keeps the centre camera's framing. In pixels.
glm::dvec2 predicted_pixel(const glm::dvec3& p, double e) {
  const double t = std::tan(fov * M_PI / 360), aspect = static_cast<double>(W) / H;
  const double Z = 6 - p.z;
  const double fx = (p.x - e) / Z + e / convergence, fy = p.y / Z;
  return {(fx / (t * aspect) + 1) * W / 2, (1 - fy / t) * H / 2};
}

double distance_to_ray(const CameraRay& ray, const glm::dvec3& p) {
  const glm::dvec3 v = p - ray.origin;
  return glm::length(v - glm::dot(v, ray.direction) * ray.direction);
}

/// The image position whose ray from `camera` passes through p, found by asking the camera
/// alone: Newton on the pixel coordinates with a finite-difference Jacobian of the ray's miss
/// (the component of p − origin across the ray, in the image's axes), from the image centre.
glm::dvec2 pixel_seeing(const Camera& camera, const glm::dvec3& p) {
  glm::dvec2 q(W / 2.0, H / 2.0);
  const CameraRay centre = camera.ray(q.x, q.y);
  // Two fixed directions across the view to measure the miss in.
  const glm::dvec3 a = glm::normalize(glm::cross(centre.direction, glm::dvec3(0, 1, 0)));
  const glm::dvec3 b = glm::cross(a, centre.direction);
  auto miss = [&](glm::dvec2 at) {
    const CameraRay r = camera.ray(at.x, at.y);
    const glm::dvec3 v = p - r.origin;
    const glm::dvec3 across = v / glm::dot(v, r.direction) - r.direction;  // at unit depth
    return glm::dvec2(glm::dot(across, a), glm::dot(across, b));
  };
  for (int k = 0; k < 20; ++k) {
    const glm::dvec2 m = miss(q);
    const double h = 1e-4;
    const glm::dvec2 mx = (miss(q + glm::dvec2(h, 0)) - m) / h, my = (miss(q + glm::dvec2(0, h)) - m) / h;
    const double det = mx.x * my.y - my.x * mx.y;
    q -= glm::dvec2(my.y * m.x - my.x * m.y, -mx.y * m.x + mx.x * m.y) / det;
  }
  return q;
}

TEST(Stereo, EyesSitApartAndSeeThePredictedPixels) {
  const CameraDesc desc = stereo_desc();
  const Camera left = stereo_camera(desc, W, H, false), right = stereo_camera(desc, W, H, true);
  // The eyes: ∓separation/2 along +x, looking the same way (parallel: no toe-in).
  EXPECT_NEAR(left.ray(0, 0).origin.x, -separation / 2, 1e-15);
  EXPECT_NEAR(right.ray(0, 0).origin.x, separation / 2, 1e-15);
  for (const glm::dvec3 p : {glm::dvec3(0.7, -0.4, 0), glm::dvec3(-1.1, 0.9, 2.5),
                             glm::dvec3(0.2, 0.3, -4)}) {
    const glm::dvec2 l = predicted_pixel(p, -separation / 2), r = predicted_pixel(p, separation / 2);
    EXPECT_LT(distance_to_ray(left.ray(l.x, l.y), p), 1e-12);
    EXPECT_LT(distance_to_ray(right.ray(r.x, r.y), p), 1e-12);
    // No vertical disparity anywhere, which toed-in cameras would give off the axis.
    EXPECT_NEAR(l.y, r.y, 1e-12);
  }
}

TEST(Stereo, ConvergencePlaneHasNoDisparityNearerPointsCross) {
  // Asked of the stereo cameras themselves: find the pixel where the left eye's ray meets a
  // point, then ask which pixel of the right eye's image does. On the convergence plane (depth
  // 6: z = 0) it is the same pixel; a nearer point (depth 4) sits further left in the right
  // image by x_right − x_left = s·(1/D − 1/Z)·W / (2·tan(fov/2)·aspect) < 0 (crossed).
  const CameraDesc desc = stereo_desc();
  const Camera left = stereo_camera(desc, W, H, false), right = stereo_camera(desc, W, H, true);
  const double t = std::tan(fov * M_PI / 360), aspect = static_cast<double>(W) / H;
  struct Case {
    glm::dvec3 p;
    double depth;
  };
  for (const Case& c : {Case{{0.8, -0.5, 0}, 6}, Case{{-0.3, 0.2, 2}, 4}, Case{{1.1, 0.6, -3}, 9}}) {
    const double disparity = separation * (1 / convergence - 1 / c.depth) * W / (2 * t * aspect);
    const glm::dvec2 l = pixel_seeing(left, c.p);
    const glm::dvec2 r = pixel_seeing(right, c.p);
    EXPECT_LT(distance_to_ray(left.ray(l.x, l.y), c.p), 1e-9);
    EXPECT_LT(distance_to_ray(right.ray(r.x, r.y), c.p), 1e-9);
    EXPECT_NEAR(r.x - l.x, disparity, 1e-7) << "depth " << c.depth;
    EXPECT_NEAR(r.y, l.y, 1e-7) << "depth " << c.depth;  // no vertical disparity
    if (c.depth < convergence) {
      EXPECT_LT(r.x - l.x, -5);  // crossed, several pixels
    } else if (c.depth > convergence) {
      EXPECT_GT(r.x - l.x, 1);  // uncrossed
    }
  }
}

/// The coverage-weighted centre of the pixels in columns [x0, x1) of a film.
glm::dvec2 centroid(const Film& film, int x0, int x1) {
  glm::dvec2 sum(0);
  double weight = 0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = x0; x < x1; ++x) {
      const double a = film.rgba(x, y)[3];
      sum += a * glm::dvec2(x + 0.5, y + 0.5);
      weight += a;
    }
  return weight > 0 ? sum / weight : glm::dvec2(-1);
}

const std::string scene_text = R"toml(
[render]
width = 96
height = 72
samples = 16
[camera]
eye = [0, 0, 6]
fov = 30
stereo = { separation = 0.5, convergence = 6 }
[[object]]
name = "on the convergence plane"
equation = "(x - 0.9)^2 + (y - 0.2)^2 + z^2 - 0.02"
bounds = { box = [[0.7, 0, -0.2], [1.1, 0.4, 0.2]] }
[[object]]
name = "nearer"
equation = "(x + 0.7)^2 + (y + 0.1)^2 + (z - 2)^2 - 0.01"
bounds = { box = [[-0.85, -0.25, 1.85], [-0.55, 0.05, 2.15]] }
)toml";

TEST(Stereo, RenderedPairShowsTheDisparities) {
  const Scene scene = build_scene(parse_scene_text(scene_text, "stereo.toml"));
  const RenderResult pair = render_view(scene);
  ASSERT_EQ(pair.film.width(), 2 * W);
  ASSERT_EQ(pair.film.height(), H);
  // The left half is the left view, exactly as the left camera renders it.
  const RenderResult left = render(scene, stereo_camera(scene.desc.camera, W, H, false));
  for (int y = 0; y < H; y += 7)
    for (int x = 0; x < W; x += 5) EXPECT_EQ(pair.film.rgba(x, y), left.film.rgba(x, y));
  EXPECT_EQ(pair.stats.primary_rays, 2u * W * H * 16);

  // The far sphere sits right of centre, the near one left: split each view at its middle.
  const glm::dvec2 far_l = centroid(pair.film, W / 2, W), far_r = centroid(pair.film, W + W / 2, 2 * W);
  const glm::dvec2 near_l = centroid(pair.film, 0, W / 2), near_r = centroid(pair.film, W, W + W / 2);
  EXPECT_NEAR(far_r.x - W, far_l.x, 0.05);
  EXPECT_NEAR(far_r.y, far_l.y, 0.05);
  const double expected = predicted_pixel({-0.7, -0.1, 2}, separation / 2).x -
                          predicted_pixel({-0.7, -0.1, 2}, -separation / 2).x;
  EXPECT_NEAR((near_r.x - W) - near_l.x, expected, 0.1);
  EXPECT_NEAR(near_r.y, near_l.y, 0.05);
}

TEST(Stereo, AnaglyphTakesRedFromTheLeftAndCyanFromTheRight) {
  std::string text = scene_text;
  text.replace(text.find("stereo = {"), 0, "stereo_output = \"anaglyph\"\n");
  const Scene scene = build_scene(parse_scene_text(text, "stereo.toml"));
  const RenderResult anaglyph = render_view(scene);
  ASSERT_EQ(anaglyph.film.width(), W);
  const RenderResult left = render(scene, stereo_camera(scene.desc.camera, W, H, false));
  const RenderResult right = render(scene, stereo_camera(scene.desc.camera, W, H, true));
  int differing = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      EXPECT_EQ(anaglyph.film.rgba(x, y)[0], left.film.rgba(x, y)[0]);
      EXPECT_EQ(anaglyph.film.rgba(x, y)[1], right.film.rgba(x, y)[1]);
      EXPECT_EQ(anaglyph.film.rgba(x, y)[2], right.film.rgba(x, y)[2]);
      differing += left.film.rgba(x, y) != right.film.rgba(x, y);
    }
  EXPECT_GT(differing, 20);  // the views do differ (the near sphere moves)
}

}  // namespace
}  // namespace zs

namespace zs {
namespace {

// Each eye's camera rays through the coherent restriction (built from Camera::affine_rays, which
// must carry the eye's window shift) hit exactly where one Jet restriction per ray does.
TEST(Stereo, CoherentRestrictionServesBothEyes) {
  const Scene scene = build_scene(parse_scene_text(R"toml(
[render]
width = 64
height = 48
strategy = "sturm"
[camera]
eye = [0, 0.4, 6]
target = [0, 0, 0]
fov = 35
stereo = { separation = 0.6, convergence = 6 }
[[object]]
surface = "kummer"
)toml", "stereo_coherent.toml"));
  for (const bool right : {false, true}) {
    const Camera eye = stereo_camera(scene.desc.camera, 64, 48, right);
    const RenderResult coherent = render(scene, eye, RenderOptions{.threads = 2, .coherent = true});
    const RenderResult jets = render(scene, eye, RenderOptions{.threads = 2, .coherent = false});
    EXPECT_GT(coherent.stats.eval.coherent, 0u);
    int hits = 0;
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 64; ++x) {
        ASSERT_EQ(coherent.film.rgba(x, y)[3], jets.film.rgba(x, y)[3]) << x << "," << y << " right " << right;
        if (!std::isfinite(jets.film.depth(x, y))) continue;
        ++hits;
        EXPECT_NEAR(coherent.film.depth(x, y), jets.film.depth(x, y), 1e-5);
      }
    EXPECT_GT(hits, 300);
  }
}

}  // namespace
}  // namespace zs
