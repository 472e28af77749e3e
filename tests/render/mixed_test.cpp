// Meshes and implicit surfaces in one Embree scene: each hides the other by depth, and each
// casts shadows on the other.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "render/integrator.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

constexpr int kSize = 40;

struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("zeroset_mixed_" + std::to_string(getpid()));
  Scratch() {
    fs::create_directories(dir);
    // A square of side 2s at height h, facing +z ("quad_z") or +y ("floor").
    std::ofstream(dir / "quad_z.off") << "OFF\n4 1 0\n-0.6 -0.6 0\n0.6 -0.6 0\n0.6 0.6 0\n-0.6 0.6 0\n4 0 1 2 3\n";
    std::ofstream(dir / "floor.off") << "OFF\n4 2 0\n-4 0 4\n4 0 4\n4 0 -4\n-4 0 -4\n3 0 1 2\n3 0 2 3\n";
  }
  ~Scratch() { fs::remove_all(dir); }
  RenderResult render_text(const std::string& text) const {
    return render(build_scene(parse_scene_text(text, (dir / "scene.toml").string())));
  }
};

const char* kHeader = R"toml(
[render]
width = 40
height = 40
samples = 1
[camera]
eye = [0, 0, 5]
fov = 40
[[object]]
name = "ball"
equation = "x^2 + y^2 + z^2 - 1"
bounds = { sphere = 1.1 }
strategy = { name = "march-bisect", step = 0.002, tolerance = 1e-10 }
)toml";

/// Pixel centre ray (docs/architecture.md §4) for the camera above: eye (0,0,5) looking down −z.
glm::dvec3 ray_direction(int i, int j) {
  const double t = std::tan(M_PI / 9);
  return glm::normalize(glm::dvec3((2 * (i + 0.5) / kSize - 1) * t, (1 - 2 * (j + 0.5) / kSize) * t, -1));
}

double sphere_t(const glm::dvec3& d) {
  const glm::dvec3 o(0, 0, 5);
  const double b = glm::dot(o, d), disc = b * b - (glm::dot(o, o) - 1);
  return disc >= 0 ? -b - std::sqrt(disc) : INFINITY;
}

/// t where the ray meets the plane z = z0 inside |x|, |y| ≤ half, else inf.
double quad_t(const glm::dvec3& d, double z0, double half) {
  const double t = (z0 - 5) / d.z;
  const glm::dvec3 p = glm::dvec3(0, 0, 5) + t * d;
  return std::abs(p.x) <= half && std::abs(p.y) <= half ? t : INFINITY;
}

void expect_depths(const RenderResult& r, double z0) {
  int quad = 0, ball = 0, wrong = 0;
  for (int j = 0; j < kSize; ++j)
    for (int i = 0; i < kSize; ++i) {
      const glm::dvec3 d = ray_direction(i, j);
      const double ts = sphere_t(d), tq = quad_t(d, z0, 0.6);
      const double expected = std::min(ts, tq);
      // Skip pixels on an outline, where either surface's edge passes close to the centre.
      const glm::dvec3 p = glm::dvec3(0, 0, 5) + (z0 - 5) / d.z * d;
      const double b = glm::dot(glm::dvec3(0, 0, 5), d);
      const double line = std::sqrt(25 - b * b);
      if (std::abs(std::abs(p.x) - 0.6) < 0.02 || std::abs(std::abs(p.y) - 0.6) < 0.02 ||
          std::abs(line - 1) < 0.01)
        continue;
      const double got = r.film.depth(i, j);
      if (std::isinf(expected) ? !std::isinf(got) : std::abs(got - expected) > 1e-4) ++wrong;
      if (tq < ts) ++quad;
      else if (std::isfinite(ts)) ++ball;
    }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(quad, 50);
  EXPECT_GT(ball, 20);
}

TEST(Mixed, MeshInFrontHidesTheImplicit) {
  Scratch s;
  const RenderResult r = s.render_text(std::string(kHeader) + R"toml(
[[object]]
mesh = "quad_z.off"
transform = [{ translate = [0, 0, 1.5] }]
)toml");
  expect_depths(r, 1.5);
}

TEST(Mixed, ImplicitInFrontHidesTheMesh) {
  Scratch s;
  const RenderResult r = s.render_text(std::string(kHeader) + R"toml(
[[object]]
mesh = "quad_z.off"
transform = [{ scale = 2 }, { translate = [0, 0, -0.5] }]
)toml");
  // Scaled by 2: half side 1.2 at z = −0.5, partly behind the ball.
  int wrong = 0, quad = 0;
  for (int j = 0; j < kSize; ++j)
    for (int i = 0; i < kSize; ++i) {
      const glm::dvec3 d = ray_direction(i, j);
      const double ts = sphere_t(d), tq = quad_t(d, -0.5, 1.2);
      const glm::dvec3 p = glm::dvec3(0, 0, 5) + (-5.5 / d.z) * d;
      const double b = glm::dot(glm::dvec3(0, 0, 5), d);
      if (std::abs(std::abs(p.x) - 1.2) < 0.03 || std::abs(std::abs(p.y) - 1.2) < 0.03 ||
          std::abs(std::sqrt(25 - b * b) - 1) < 0.01)
        continue;
      const double expected = std::min(ts, tq), got = r.film.depth(i, j);
      if (std::isinf(expected) ? !std::isinf(got) : std::abs(got - expected) > 1e-4) ++wrong;
      if (std::isfinite(tq) && tq < ts) ++quad;
    }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(quad, 50);
}

/// Brightness of a pixel: sum of its colour channels.
float brightness(const RenderResult& r, int i, int j) {
  const auto& c = r.film.rgba(i, j);
  return c[0] + c[1] + c[2];
}

/// The pixel a world point projects to, for a camera (eye, target, up) with a 50° field of view
/// (docs/architecture.md §4, inverted).
void pixel_of(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up, glm::dvec3 point, int& i, int& j) {
  const glm::dvec3 w = glm::normalize(eye - target), u = glm::normalize(glm::cross(up, w));
  const glm::dvec3 v = glm::cross(w, u), d = point - eye;
  const double t = std::tan(25 * M_PI / 180);
  const double fx = glm::dot(d, u) / -glm::dot(d, w), fy = glm::dot(d, v) / -glm::dot(d, w);
  i = static_cast<int>((fx / t + 1) / 2 * kSize);
  j = static_cast<int>((1 - fy / t) / 2 * kSize);
}

const char* kMatteBall = R"toml(
[material.matte]
diffuse = [0.8, 0.8, 0.8]
specular = [0, 0, 0]
ambient = [0.05, 0.05, 0.05]
[[object]]
name = "ball"
equation = "x^2 + (y - 1)^2 + z^2 - 0.25"
bounds = { sphere = 2 }
material = "matte"
)toml";

TEST(Mixed, ImplicitCastsAShadowOnAMesh) {
  Scratch s;
  // The ball (centre (0, 1, 0), radius ½) over a floor, light along (1, −1, 0): the shadow of
  // the centre falls on the floor at (1, 0, 0). Seen from above.
  const RenderResult r = s.render_text(std::string(R"toml(
[render]
width = 40
height = 40
samples = 1
[camera]
eye = [0, 6, 0]
target = [0, 0, 0]
up = [0, 0, -1]
fov = 50
[[light]]
direction = [1, -1, 0]
[[object]]
mesh = "floor.off"
material = "matte"
)toml") + kMatteBall);
  int i, j;
  pixel_of({0, 6, 0}, {0, 0, 0}, {0, 0, -1}, {1, 0, 0}, i, j);
  EXPECT_NEAR(brightness(r, i, j), 3 * 0.05f, 1e-4) << "floor in the ball's shadow: ambient only";
  EXPECT_NEAR(r.film.depth(i, j), std::sqrt(36.0 + 1), 0.05);  // and it is the floor we see
  pixel_of({0, 6, 0}, {0, 0, 0}, {0, 0, -1}, {-1.2, 0, 0}, i, j);
  // Lit floor: ambient + diffuse · cos 45°.
  EXPECT_NEAR(brightness(r, i, j), 3 * (0.05f + 0.8f * std::sqrt(0.5f)), 1e-3);
}

TEST(Mixed, MeshCastsAShadowOnAnImplicit) {
  Scratch s;
  // Light straight down; seen from the side. A square mesh at y = 3 over the ball puts its top
  // in shadow.
  const std::string base = std::string(R"toml(
[render]
width = 40
height = 40
samples = 1
[camera]
eye = [0, 1, 5]
target = [0, 1, 0]
fov = 50
[[light]]
direction = [0, -1, 0]
)toml") + kMatteBall;
  const RenderResult open = s.render_text(base);
  const RenderResult covered = s.render_text(base + R"toml(
[[object]]
mesh = "quad_z.off"
transform = [{ rotate = { axis = [1, 0, 0], angle = -90 } }, { translate = [0, 3, 0] }]
)toml");
  // A point on the upper front of the ball, normal (0, 0.6, 0.8).
  int i, j;
  pixel_of({0, 1, 5}, {0, 1, 0}, {0, 1, 0}, {0, 1.3, 0.4}, i, j);
  // Lit from straight above: ambient + diffuse · n_y, with the normal the pixel actually hit.
  const float n_y = open.film.normal(i, j)[1];
  EXPECT_GT(n_y, 0.4f);
  EXPECT_NEAR(brightness(open, i, j), 3 * (0.05f + 0.8f * n_y), 1e-4) << "lit from above";
  EXPECT_NEAR(brightness(covered, i, j), 3 * 0.05f, 1e-4) << "in the mesh's shadow";
  EXPECT_NEAR(covered.film.depth(i, j), open.film.depth(i, j), 1e-6);  // the same ball point
}

}  // namespace
}  // namespace zs

namespace zs {
namespace {

TEST(Mixed, OneMeshFileUsedTwiceIsBuiltOnce) {
  Scratch s;
  const std::string text = std::string(kHeader) + R"toml(
[[object]]
mesh = "quad_z.off"
transform = [{ translate = [-1, 0, 1.5] }]
[[object]]
mesh = "quad_z.off"
transform = [{ translate = [1, 0, 1.5] }]
)toml";
  const Scene scene = build_scene(parse_scene_text(text, (s.dir / "scene.toml").string()));
  ASSERT_EQ(scene.meshes.size(), 2u);
  EXPECT_EQ(scene.meshes[0].mesh.get(), scene.meshes[1].mesh.get());  // read once
  const RenderResult r = render(scene);
  EXPECT_EQ(r.stats.mesh_prototypes, 1u);  // one triangle scene, two instances
  // Both instances are there: left and right of the centre, at the quad's depth.
  // (Depth is the distance along the ray, which meets the plane z = 1.5 after 3.5 / −d.z.)
  EXPECT_NEAR(r.film.depth(6, 20), 3.5 / -ray_direction(6, 20).z, 1e-4);
  EXPECT_NEAR(r.film.depth(33, 20), 3.5 / -ray_direction(33, 20).z, 1e-4);
}

TEST(Mixed, AScenePaysOnlyForWhatItUses) {
  Scratch s;
  const RenderResult r = s.render_text(kHeader);
  EXPECT_EQ(r.stats.mesh_prototypes, 0u);  // no mesh: no triangle geometry
  EXPECT_FALSE(r.stats.texture_system);     // no image: no texture system
  EXPECT_EQ(r.stats.reflection_rays, 0u);   // no mirror: no reflection rays
}

}  // namespace
}  // namespace zs
