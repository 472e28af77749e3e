// Ray cones and texture footprints (render/footprint) against closed forms: the ellipse a cone
// leaves on a plane at a known angle, a triangle's uv gradients, the spherical mapping's
// gradients against finite differences; and, end to end, a checkerboard plane receding to the
// horizon at 1 spp against its box-filtered average computed here from the checker itself.
#include "render/footprint.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <OpenImageIO/imagebuf.h>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "render/integrator.h"
#include "render/phong.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

TEST(Footprint, ConeOnAPlaneAtAKnownAngle) {
  // A ray at θ from the plane's normal: the cone's width w across, w / cos θ along the ray's
  // projection onto the plane.
  const glm::dvec3 n(0, 1, 0);
  for (double degrees : {0.0, 30.0, 60.0, 80.0}) {
    const double theta = degrees * M_PI / 180;
    const glm::dvec3 d(0, -std::cos(theta), -std::sin(theta));
    glm::dvec3 dpdx, dpdy;
    const double w = 0.01;
    surface_footprint(d, n, w, dpdx, dpdy);
    const std::string what = "θ = " + std::to_string(degrees) + "°";
    EXPECT_NEAR(glm::length(dpdx), w / std::cos(theta), 1e-15) << what;
    EXPECT_NEAR(glm::length(dpdy), w, 1e-15) << what;
    EXPECT_NEAR(glm::dot(dpdx, n), 0, 1e-15) << what;  // both in the plane
    EXPECT_NEAR(glm::dot(dpdy, n), 0, 1e-15) << what;
    if (degrees > 0) {
      EXPECT_NEAR(std::abs(dpdx.z), w / std::cos(theta), 1e-15) << what;
    }
  }
  // A grazing ray stays finite: at most 64 w.
  glm::dvec3 dpdx, dpdy;
  surface_footprint(glm::normalize(glm::dvec3(0, -1e-9, -1)), {0, 1, 0}, 1, dpdx, dpdy);
  EXPECT_NEAR(glm::length(dpdx), 64, 1e-9);
}

TEST(Footprint, ConeWidthGrowsWithDistance) {
  const RayCone cone{0.5, 0.01};
  EXPECT_DOUBLE_EQ(cone.width_at(0), 0.5);
  EXPECT_DOUBLE_EQ(cone.width_at(100), 1.5);
  EXPECT_TRUE(RayCone{}.empty());
}

TEST(Footprint, TriangleUvGradientsOfAnAffineMap) {
  // uv = A·(x, y) + b on a triangle in a tilted plane: the gradients give A's rows, projected
  // into the plane.
  const glm::dvec3 p0(0, 0, 0), p1(2, 0, 1), p2(0, 3, 0);
  auto uv = [](const glm::dvec3& p) {  // affine in the plane's own coordinates
    return glm::dvec2(0.5 * p.x - 0.25 * p.y + 0.1, 0.2 * p.x + 0.7 * p.y - 0.3);
  };
  glm::dvec3 gu, gv;
  triangle_uv_gradients(p0, p1, p2, uv(p0), uv(p1), uv(p2), gu, gv);
  // Any in-plane step dp changes uv by exactly uv(p + dp) − uv(p).
  const glm::dvec3 steps[3] = {p1 - p0, p2 - p0, 0.3 * (p1 - p0) - 0.8 * (p2 - p0)};
  for (const glm::dvec3& dp : steps) {
    const glm::dvec2 want = uv(p0 + dp) - uv(p0);
    EXPECT_NEAR(glm::dot(gu, dp), want.x, 1e-14);
    EXPECT_NEAR(glm::dot(gv, dp), want.y, 1e-14);
  }
  // And nothing out of the plane.
  const glm::dvec3 normal = glm::normalize(glm::cross(p1 - p0, p2 - p0));
  EXPECT_NEAR(glm::dot(gu, normal), 0, 1e-14);
  EXPECT_NEAR(glm::dot(gv, normal), 0, 1e-14);
}

TEST(Footprint, SphericalGradientsMatchFiniteDifferences) {
  const glm::dvec3 points[] = {{0.3, 0.5, -0.8}, {-1, 0.2, 0.1}, {0.6, -0.7, 0.4}};
  const double scale = 3;
  for (const glm::dvec3& p : points) {
    glm::dvec3 gs, gt;
    spherical_gradients(p, scale, gs, gt);
    for (int k = 0; k < 3; ++k) {
      glm::dvec3 h(0);
      h[k] = 1e-6;
      double s1, t1, s0, t0;
      spherical_coordinates(p + h, scale, s1, t1);
      spherical_coordinates(p - h, scale, s0, t0);
      EXPECT_NEAR(gs[k], (s1 - s0) / 2e-6, 1e-6) << "ds/dp" << k;
      EXPECT_NEAR(gt[k], (t1 - t0) / 2e-6, 1e-6) << "dt/dp" << k;
    }
  }
}

TEST(Footprint, DirectionFootprintSpansTheCone) {
  const glm::dvec3 d = glm::normalize(glm::dvec3(0.2, -0.5, 0.8));
  glm::dvec3 ddx, ddy;
  direction_footprint(d, 0.003, ddx, ddy);
  EXPECT_NEAR(glm::length(ddx), 0.003, 1e-15);
  EXPECT_NEAR(glm::length(ddy), 0.003, 1e-15);
  EXPECT_NEAR(glm::dot(ddx, d), 0, 1e-15);
  EXPECT_NEAR(glm::dot(ddy, d), 0, 1e-15);
  EXPECT_NEAR(glm::dot(ddx, ddy), 0, 1e-15);
}

// The checkerboard: a 64×64 texture of 8×8-texel squares, tiled on a 400 × 400 ground quad
// 100 times each way, so that a square is 0.5 world units.
constexpr int kTexels = 64, kSquare = 8;
constexpr double kHalf = 200, kRepeat = 100;
constexpr int kWidth = 96, kHeight = 64;

double checker(double s, double t) {
  const double fs = s - std::floor(s), ft = t - std::floor(t);
  const int i = static_cast<int>(fs * kTexels) / kSquare, j = static_cast<int>(ft * kTexels) / kSquare;
  return (i + j) % 2 == 0 ? 1.0 : 0.0;
}

struct Ground {
  fs::path dir = fs::temp_directory_path() / ("zeroset_footprint_" + std::to_string(getpid()));
  Ground() {
    fs::create_directories(dir);
    OIIO::ImageBuf buf(OIIO::ImageSpec(kTexels, kTexels, 3, OIIO::TypeDesc::FLOAT));
    for (int y = 0; y < kTexels; ++y)
      for (int x = 0; x < kTexels; ++x) {
        const float v = ((x / kSquare + y / kSquare) % 2 == 0) ? 1.0f : 0.0f;
        const float rgb[3] = {v, v, v};
        buf.setpixel(x, y, rgb);
      }
    EXPECT_TRUE(buf.write((dir / "checker.exr").string()));
    // y = 0, facing +y; uv (0, 0) at (−200, 0, 200), u along +x, v along −z.
    std::ofstream(dir / "ground.obj") << "v -200 0 200\nv 200 0 200\nv 200 0 -200\nv -200 0 -200\n"
                                         "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                                         "vn 0 1 0\nf 1/1/1 2/2/1 3/3/1 4/4/1\n";
  }
  ~Ground() { fs::remove_all(dir); }
  RenderResult render(int samples) const {
    const std::string text = R"toml(
[render]
width = 96
height = 64
background = [0, 0, 0]
samples = )toml" + std::to_string(samples) + R"toml(
[camera]
eye = [0, 1, 0]
target = [0, 0.8, -10]
fov = 40
[[light]]
direction = [0, -1, 0]
[material.ground]
diffuse = { texture = "checker.exr", scale = 100 }
ambient = [0, 0, 0]
specular = [0, 0, 0]
[[object]]
mesh = "ground.obj"
material = "ground"
)toml";
    return zs::render(build_scene(parse_scene_text(text, (dir / "scene.toml").string())));
  }
};

/// The camera ray of image position (px, py), written out from docs/architecture.md §4.
glm::dvec3 ray_direction(double px, double py) {
  const glm::dvec3 eye(0, 1, 0), target(0, 0.8, -10), up(0, 1, 0);
  const glm::dvec3 w = glm::normalize(eye - target), u = glm::normalize(glm::cross(up, w)),
                   v = glm::cross(w, u);
  const double t = std::tan(20 * M_PI / 180);
  const double fx = (2 * px / kWidth - 1) * t * kWidth / kHeight, fy = (1 - 2 * py / kHeight) * t;
  return glm::normalize(fx * u + fy * v - w);
}

/// The checker seen along d from the eye (0 for a miss), and the distance to the ground.
double seen(const glm::dvec3& d, double* distance = nullptr) {
  if (!(d.y < 0)) return 0;
  const double t = 1 / -d.y;  // eye height 1
  const glm::dvec3 p = glm::dvec3(0, 1, 0) + t * d;
  if (distance) *distance = t;
  if (std::abs(p.x) > kHalf || std::abs(p.z) > kHalf) return 0;
  const double u = (p.x + kHalf) / (2 * kHalf), v = (kHalf - p.z) / (2 * kHalf);
  return checker(u * kRepeat, (1 - v) * kRepeat);
}

/// The pixel's box-filtered checker: the mean of n × n stratified points.
double box_filtered(int i, int j, int n) {
  double sum = 0;
  for (int b = 0; b < n; ++b)
    for (int a = 0; a < n; ++a) sum += seen(ray_direction(i + (a + 0.5) / n, j + (b + 0.5) / n));
  return sum / (n * n);
}

TEST(Footprint, RecedingCheckerboardAtOneSampleApproachesItsBoxFilter) {
  Ground ground;
  const RenderResult one = ground.render(1), many = ground.render(64);
  // Far rows: where a pixel's centre sees the ground beyond 20 units, so that a square (0.5
  // units) is smaller than a pixel (at 20 units a pixel is 20 · 2 tan 20° / 64 = 0.23 units;
  // the ground's foreshortening makes it ~4 squares deep).
  double sum = 0, sum_many = 0, sum_between = 0;
  int pixels = 0, rows = 0;
  for (int j = 0; j < kHeight; ++j) {
    double distance = 0;
    if (seen(ray_direction(kWidth / 2.0, j + 0.5), &distance), !(distance > 20)) continue;
    ++rows;
    for (int i = 0; i < kWidth; ++i) {
      const double box = box_filtered(i, j, 16);
      sum += std::abs(one.film.rgba(i, j)[0] - box);
      sum_many += std::abs(many.film.rgba(i, j)[0] - box);
      sum_between += std::abs(one.film.rgba(i, j)[0] - many.film.rgba(i, j)[0]);
      ++pixels;
    }
  }
  const double mean = sum / pixels;
  // The figures the issue asks for: 1 spp against the box filter (and against the renderer's
  // own 64 spp, the issue's measure), and 64 spp against the box filter.
  std::printf("far rows: %d, mean |1 spp - box filter| = %.4f, |1 spp - 64 spp| = %.4f, "
              "|64 spp - box filter| = %.4f\n",
              rows, mean, sum_between / pixels, sum_many / pixels);
  EXPECT_LT(sum_many / pixels, 0.1);
  EXPECT_GE(rows, 4);
  // Measured 0.070 with the ray cones (5 rows; 0.036 against 64 spp), 0.403 reading level 0
  // only (0.393 against 64 spp): every pixel a random texel of the black-and-white checker
  // where the box filter is nearly 0.5 grey.
  EXPECT_LT(mean, 0.1);
}

TEST(Footprint, TexturedPlaneHeadOnReadsTheCoarseLevelTheFootprintAsks) {
  // A 64-texel checker of 1-texel squares on a 2 × 2 quad seen head-on from 5 units by a 32-pixel
  // image of 2·5·tan 20° = 3.64 units: a pixel is 3.64 / 32 / 2 · 64 = 3.6 texels wide, level ~2,
  // where the squares have averaged to grey. Level 0 would show 0 or 1 in every pixel.
  fs::path dir = fs::temp_directory_path() / ("zeroset_headon_" + std::to_string(getpid()));
  fs::create_directories(dir);
  OIIO::ImageBuf buf(OIIO::ImageSpec(64, 64, 3, OIIO::TypeDesc::FLOAT));
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const float v = (x + y) % 2 == 0 ? 1.0f : 0.0f, rgb[3] = {v, v, v};
      buf.setpixel(x, y, rgb);
    }
  ASSERT_TRUE(buf.write((dir / "fine.exr").string()));
  std::ofstream(dir / "quad.obj") << "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n"
                                     "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n";
  const RenderResult r = render(build_scene(parse_scene_text(R"toml(
[render]
width = 32
height = 32
samples = 1
[camera]
eye = [0, 0, 5]
fov = 40
[[light]]
direction = [0, 0, -1]
[material.m]
diffuse = { texture = "fine.exr" }
ambient = [0, 0, 0]
specular = [0, 0, 0]
[[object]]
mesh = "quad.obj"
material = "m"
)toml",
                                                             (dir / "scene.toml").string())));
  fs::remove_all(dir);
  for (int j = 12; j < 20; ++j)
    for (int i = 12; i < 20; ++i) EXPECT_NEAR(r.film.rgba(i, j)[0], 0.5, 0.02) << i << ", " << j;
}

TEST(Footprint, EnvironmentLookupsReadTheConesLevel) {
  // Fine checkers as a lat-long map (256 × 128: 1.4° texels) and as six cube faces (64²: 1.4° at
  // a face's centre), seen directly and in a flat mirror by a 32-pixel, 90° camera: a pixel
  // spans 2.8°, two texels, so it reads a level where the checker has averaged to grey. Level
  // 0 gives 0 or 1 (one texel).
  fs::path dir = fs::temp_directory_path() / ("zeroset_envlod_" + std::to_string(getpid()));
  fs::create_directories(dir);
  auto write_checker = [&](const std::string& name, int w, int h) {
    OIIO::ImageBuf buf(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT));
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float v = (x + y) % 2 == 0 ? 1.0f : 0.0f, rgb[3] = {v, v, v};
        buf.setpixel(x, y, rgb);
      }
    ASSERT_TRUE(buf.write((dir / name).string()));
  };
  write_checker("sky.exr", 256, 128);
  for (const char* face : {"px", "nx", "py", "ny", "pz", "nz"})
    write_checker(std::string("cube_") + face + ".exr", 64, 64);
  std::ofstream(dir / "mirror.obj") << "v -10 -1 10\nv 10 -1 10\nv 10 -1 -10\nv -10 -1 -10\n"
                                       "f 1 2 3 4\n";
  auto render_with = [&](const std::string& environment, bool mirror) {
    std::string text = R"toml(
[render]
width = 32
height = 32
samples = 1
max_depth = 1
[camera]
eye = [0, 0, 0]
target = [0.3, 0, -1]
fov = 90
[environment]
)toml" + environment + "\n";
    if (mirror)
      text += R"toml(
[material.mirror]
diffuse = [0, 0, 0]
specular = [0, 0, 0]
ambient = [0, 0, 0]
reflect = 1
[[object]]
mesh = "mirror.obj"
material = "mirror"
)toml";
    return render(build_scene(parse_scene_text(text, (dir / "scene.toml").string())));
  };
  const RenderResult latlong = render_with("latlong = \"sky.exr\"", false);
  const RenderResult cube = render_with("cubemap = \"cube_{face}.exr\"", false);
  const RenderResult mirrored = render_with("cubemap = \"cube_{face}.exr\"", true);
  fs::remove_all(dir);
  // The upper half sees the sky (directly in all three); the lower half of `mirrored` sees it in
  // the mirror, 2 units away: a flat mirror keeps the cone, so the level is the same.
  double worst[3] = {0, 0, 0};
  for (int j = 4; j < 28; j += 3)
    for (int i = 4; i < 28; i += 3) {
      if (j >= 12 && j < 20) continue;  // the horizon: the mirror's far edge
      const std::string at = std::to_string(i) + ", " + std::to_string(j);
      const double values[3] = {j < 12 ? latlong.film.rgba(i, j)[0] : 0.5f, cube.film.rgba(i, j)[0],
                                mirrored.film.rgba(i, j)[0]};
      for (int k = 0; k < 3; ++k) worst[k] = std::max(worst[k], std::abs(values[k] - 0.5));
    }
  std::printf("largest |pixel − 0.5|: lat-long %.3f, cube %.3f, mirrored cube %.3f\n", worst[0],
              worst[1], worst[2]);
  EXPECT_LT(worst[0], 0.05) << "lat-long";
  EXPECT_LT(worst[1], 0.05) << "cube";
  EXPECT_LT(worst[2], 0.05) << "mirrored cube";
}

}  // namespace
}  // namespace zs
