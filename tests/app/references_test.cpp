// The committed references of `zeroset batch` (tests/references/*.png) against expectations
// that do not come from the renderer that wrote them (tests/references/README.md):
// - every reference: its silhouette — which pixels show a surface and which the background — is
//   the long-double reference tracer's (app/stress_reference: its own camera rays, dense sampling
//   and bisection in long double, no Embree, no root finder), pixel by pixel away from the edges
//   and tangent contacts; the one mesh, a square floor, is intersected here in closed form;
// - the catalogue sphere: every pixel's colour is the Phong formula of docs/scene-format.md
//   evaluated here on the closed-form ray–sphere hit, to within one 8-bit code;
// - the 17 references of one sample per pixel and one implicit object: every pixel away from an
//   edge is that Phong formula at the long-double tracer's hit, with the normal from the field's
//   gradient and shadows found by sampling the field towards each light, within two codes.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "app/stress_reference.h"
#include "image/image_io.h"
#include "render/integrator.h"
#include "scene/scene.h"
#include "scene/scene_file.h"
#include "scene/scene_input.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

const fs::path kScenes = fs::path(ZS_TEST_DIR) / "scenes";
const fs::path kReferences = fs::path(ZS_TEST_DIR) / "references";

std::vector<std::string> reference_names() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(kReferences))
    if (entry.path().extension() == ".png") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// 8-bit code of a linear value as the PNG writer stores it (sRGB, clamped).
int code_of(double linear) {
  const double c = std::clamp(linear, 0.0, 1.0);
  return static_cast<int>(std::lround(255 * srgb_encode(static_cast<float>(c))));
}

struct Codes {
  int r, g, b;
};

Codes codes_at(const LoadedImage& image, int x, int y) {
  const size_t i = (static_cast<size_t>(y) * image.width + x) * image.channels;
  auto code = [&](int c) { return static_cast<int>(std::lround(255 * image.pixels[i + c])); };
  return {code(0), code(1), code(2)};
}

/// The ray of pixel (i, j)'s centre, docs/architecture.md §4, written out (perspective only).
void camera_ray(const CameraDesc& c, int W, int H, int i, int j, glm::dvec3& o, glm::dvec3& d) {
  const glm::dvec3 w = glm::normalize(c.eye - c.target);
  const glm::dvec3 u = glm::normalize(glm::cross(c.up, w));
  const glm::dvec3 v = glm::cross(w, u);
  const double t = std::tan(c.fov * M_PI / 360);
  const double fx = (2 * (i + 0.5) / W - 1) * t * W / H, fy = (1 - 2 * (j + 0.5) / H) * t;
  o = c.eye;
  d = glm::normalize(fx * u + fy * v - w);
}

class Reference : public ::testing::TestWithParam<std::string> {};

TEST_P(Reference, SilhouetteIsTheLongDoubleTracers) {
  const std::string name = GetParam();
  const fs::path scene_path = kScenes / (name + ".toml");
  ASSERT_TRUE(fs::exists(scene_path)) << "a reference without its scene: " << name;
  const Scene scene = build_scene(read_any_scene_file(scene_path.string()));
  const LoadedImage image = read_image_values((kReferences / (name + ".png")).string());
  const int W = scene.desc.render.width, H = scene.desc.render.height;
  ASSERT_EQ(image.width, W);
  ASSERT_EQ(image.height, H);

  const ReferenceRender reference = reference_render(scene);
  // Hits of the reference tracer; the one mesh in these scenes is examples/meshes/floor.off,
  // the square |x|, |z| ≤ 8 of the plane y = 0 (placed unmoved), hit here in closed form.
  std::vector<char> hit(static_cast<size_t>(W) * H), unsure(hit.size());
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const size_t k = static_cast<size_t>(j) * W + i;
      hit[k] = std::isfinite(reference.film.depth(i, j));
      unsure[k] = reference.film.unresolved(i, j) > 0;
      if (!scene.meshes.empty()) {
        ASSERT_EQ(scene.meshes.size(), 1u);
        ASSERT_EQ(scene.meshes[0].world_from_object, glm::dmat4(1.0));
        glm::dvec3 o, d;
        camera_ray(scene.desc.camera, W, H, i, j, o, d);
        const double t = -o.y / d.y;
        const glm::dvec3 p = o + t * d;
        if (t > 0 && std::abs(p.x) <= 8 && std::abs(p.z) <= 8) hit[k] = true;
      }
    }
  // Pixels next to a change of hit, or next to a tangent contact, may go either way (and with
  // several samples per pixel blend): compared are the others.
  auto at = [&](const std::vector<char>& plane, int i, int j) {
    return plane[static_cast<size_t>(std::clamp(j, 0, H - 1)) * W + std::clamp(i, 0, W - 1)];
  };
  // What a miss shows: the background, or a uniform environment's colour (reflect_spheres).
  const EnvironmentDesc& env = scene.desc.environment;
  ASSERT_TRUE(env.kind == EnvironmentDesc::Kind::none || env.kind == EnvironmentDesc::Kind::color) << name;
  const glm::dvec3 bg = env.kind == EnvironmentDesc::Kind::color ? env.color * env.intensity : scene.desc.render.background;
  const Codes background{code_of(bg.r), code_of(bg.g), code_of(bg.b)};
  int compared = 0, hits = 0, mismatches = 0;
  std::string first;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      bool edge = false;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di)
          edge = edge || at(unsure, i + di, j + dj) || at(hit, i + di, j + dj) != at(hit, i, j);
      if (edge) continue;
      ++compared;
      const Codes c = codes_at(image, i, j);
      const bool shows_background = std::abs(c.r - background.r) <= 1 && std::abs(c.g - background.g) <= 1 &&
                                    std::abs(c.b - background.b) <= 1;
      if (at(hit, i, j)) ++hits;
      if (shows_background == static_cast<bool>(at(hit, i, j))) {
        if (!mismatches++) first = std::to_string(i) + "," + std::to_string(j);
      }
    }
  EXPECT_EQ(mismatches, 0) << name << ": first at pixel " << first;
  EXPECT_GT(compared, W * H / 2) << name << ": too much of the image is edge";
  EXPECT_GT(hits, W * H / 40) << name << ": the surface is (nearly) out of the picture";
}

INSTANTIATE_TEST_SUITE_P(Committed, Reference, ::testing::ValuesIn(reference_names()),
                         [](const auto& test) { return test.param; });

TEST(References, EveryReferenceHasItsSceneAndEverySceneItsReference) {
  std::vector<std::string> scenes;
  for (const auto& entry : fs::directory_iterator(kScenes))
    if (entry.path().extension() == ".toml") scenes.push_back(entry.path().stem().string());
  std::sort(scenes.begin(), scenes.end());
  EXPECT_EQ(scenes, reference_names());
  EXPECT_EQ(reference_names().size(), 23u);
}

TEST(References, CatalogueSphereIsPhongOnTheClosedFormHit) {
  // cat_sphere_closed_form: the unit sphere in "gold" (diffuse [0.85, 0.58, 0.2], specular
  // [0.6, 0.55, 0.45], shininess 50, ambient 0.15 × diffuse), the catalogue camera, the two
  // default lights. Colour = ambient + Σ light·(diffuse·(N·L) + specular·(R·V)^shininess) over
  // the lights with N·L > 0 (a convex surface shadows nothing else), R = 2(N·L)N − L, V = −d.
  const Scene scene = build_scene(read_any_scene_file((kScenes / "cat_sphere_closed_form.toml").string()));
  const LoadedImage image = read_image_values((kReferences / "cat_sphere_closed_form.png").string());
  const int W = scene.desc.render.width, H = scene.desc.render.height;
  ASSERT_EQ(image.width, W);
  const glm::dvec3 diffuse(0.85, 0.58, 0.2), specular(0.6, 0.55, 0.45), ambient = 0.15 * diffuse;
  ASSERT_EQ(scene.lights.size(), 2u);
  int shaded = 0, off = 0;
  std::string first;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      glm::dvec3 o, d;
      camera_ray(scene.desc.camera, W, H, i, j, o, d);
      const double b = glm::dot(o, d), disc = b * b - (glm::dot(o, o) - 1);
      if (disc < 0.05) continue;  // misses, and the silhouette (its own test)
      const glm::dvec3 p = o + (-b - std::sqrt(disc)) * d, n = p;
      glm::dvec3 colour = ambient;
      bool near_terminator = false;
      for (const Light& light : scene.lights) {
        const glm::dvec3 l = light.directional ? -glm::normalize(light.direction) : glm::normalize(light.position - p);
        const double nl = glm::dot(n, l);
        if (std::abs(nl) < 0.02) near_terminator = true;
        if (nl <= 0) continue;
        const glm::dvec3 r = 2 * nl * n - l;
        colour += light.radiance * (diffuse * nl + specular * std::pow(std::max(0.0, glm::dot(r, -d)), 50.0));
      }
      if (near_terminator) continue;
      ++shaded;
      const Codes c = codes_at(image, i, j);
      if (std::abs(c.r - code_of(colour.r)) > 1 || std::abs(c.g - code_of(colour.g)) > 1 ||
          std::abs(c.b - code_of(colour.b)) > 1) {
        if (!off++)
          first = std::to_string(i) + "," + std::to_string(j) + ": " + std::to_string(c.r) + " " + std::to_string(c.g) +
                  " " + std::to_string(c.b) + " for " + std::to_string(code_of(colour.r)) + " " +
                  std::to_string(code_of(colour.g)) + " " + std::to_string(code_of(colour.b));
      }
    }
  EXPECT_GT(shaded, 300);
  EXPECT_EQ(off, 0) << "first at " << first;
}

/// One implicit object's field in world coordinates, as the scene places it.
struct WorldField {
  const ImplicitObject& object;
  glm::dmat4 object_from_world;
  glm::dmat3 normals;  ///< (M⁻¹)ᵀ, written out here
  explicit WorldField(const ImplicitObject& o)
      : object(o),
        object_from_world(glm::inverse(o.world_from_object())),
        normals(glm::transpose(glm::inverse(glm::dmat3(o.world_from_object())))) {}
  glm::dvec3 local(const glm::dvec3& p) const { return glm::dvec3(object_from_world * glm::dvec4(p, 1)); }
  double operator()(const glm::dvec3& p) const {
    const glm::dvec3 q = local(p);
    return object.field().eval(q.x, q.y, q.z);
  }
  /// ∇f by central differences in object space, carried to the world.
  glm::dvec3 gradient(const glm::dvec3& p) const {
    const glm::dvec3 q = local(p);
    const double h = 1e-6 * object.bounds().diagonal();
    glm::dvec3 g;
    for (int a = 0; a < 3; ++a) {
      glm::dvec3 e(0);
      e[a] = h;
      const glm::dvec3 qp = q + e, qm = q - e;
      g[a] = (object.field().eval(qp.x, qp.y, qp.z) - object.field().eval(qm.x, qm.y, qm.z)) / (2 * h);
    }
    return normals * g;
  }
};

/// Whether the world point p lies inside the object's bounds (in object space, written out).
bool inside_bounds(const WorldField& f, const glm::dvec3& p) {
  const Bounds& b = f.object.bounds();
  const glm::dvec3 q = f.local(p);
  if (b.kind == Bounds::Kind::sphere) return glm::length(q) <= b.radius;
  return glm::all(glm::lessThanEqual(b.lo, q)) && glm::all(glm::lessThanEqual(q, b.hi));
}

/// Whether the segment from p towards the light crosses f's zero set inside the bounds: 4000
/// samples from just off the surface, a sign change between two samples inside the bounds.
bool shadowed(const WorldField& f, const glm::dvec3& p, const glm::dvec3& to_light, double length) {
  const double size = f.object.bounds().diagonal() * 4;  // the bounds lie within this of p
  const double end = std::min(length, size), start = 1e-4 * f.object.bounds().diagonal();
  constexpr int n = 4000;
  double previous = NAN;
  for (int k = 0; k <= n; ++k) {
    const glm::dvec3 q = p + (start + (end - start) * k / n) * to_light;
    if (!inside_bounds(f, q)) {
      previous = NAN;
      continue;
    }
    const double g = f(q);
    if (std::isfinite(previous) && std::isfinite(g) && ((g < 0) != (previous < 0) || g == 0)) return true;
    previous = g;
  }
  return false;
}

// One sample per pixel, one implicit object, no mirror: each pixel away from edges is the Phong
// colour of docs/scene-format.md at the long-double tracer's hit — normal from the field's
// gradient (facing the viewer, the back material where the viewer is on the f < 0 side),
// shadows by sampling the field towards each light — within two 8-bit codes.
class ReferenceShading : public ::testing::TestWithParam<std::string> {};

TEST_P(ReferenceShading, PixelsArePhongAtTheLongDoubleHit) {
  const std::string name = GetParam();
  const Scene scene = build_scene(read_any_scene_file((kScenes / (name + ".toml")).string()));
  const LoadedImage image = read_image_values((kReferences / (name + ".png")).string());
  ASSERT_EQ(scene.desc.render.samples, 1);
  ASSERT_EQ(scene.objects.size(), 1u);
  ASSERT_TRUE(scene.meshes.empty());
  const int W = scene.desc.render.width, H = scene.desc.render.height;
  const ReferenceRender reference = reference_render(scene);
  const WorldField f(*scene.objects[0]);
  const CameraDesc& cam = scene.desc.camera;
  const glm::dvec3 w = glm::normalize(cam.eye - cam.target), u = glm::normalize(glm::cross(cam.up, w));
  const glm::dvec3 v = glm::cross(w, u);
  const double half = cam.orthographic ? cam.height / 2 : std::tan(cam.fov * M_PI / 360);
  // Per pixel: a state (miss, or which lights shadow it and which side is seen) and a colour.
  std::vector<int> state(static_cast<size_t>(W) * H, -1);
  std::vector<glm::dvec3> colour(state.size());
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const size_t k = static_cast<size_t>(j) * W + i;
      const double depth = reference.film.depth(i, j);
      if (!std::isfinite(depth) || reference.film.unresolved(i, j) > 0) continue;
      const double fx = (2 * (i + 0.5) / W - 1) * half * W / H, fy = (1 - 2 * (j + 0.5) / H) * half;
      const glm::dvec3 o = cam.orthographic ? cam.eye + fx * u + fy * v : cam.eye;
      const glm::dvec3 d = cam.orthographic ? -w : glm::normalize(fx * u + fy * v - w);
      const glm::dvec3 p = o + depth * d;
      glm::dvec3 n = f.gradient(p);
      if (!(glm::length(n) > 0)) continue;
      n = glm::normalize(n);
      const bool back = glm::dot(n, d) > 0;
      if (back) n = -n;
      if (glm::dot(n, -d) < 0.05) continue;  // grazing
      const Material& m = scene.materials[back ? f.object.back_material : f.object.front_material];
      glm::dvec3 c = m.ambient;
      int s = back ? 1 : 0;
      bool unsure = false;
      for (size_t l = 0; l < scene.lights.size(); ++l) {
        const Light& light = scene.lights[l];
        const glm::dvec3 to = light.directional ? -light.direction : light.position - p;
        const glm::dvec3 L = glm::normalize(to);
        const double nl = glm::dot(n, L);
        if (std::abs(nl) < 0.05) unsure = true;
        if (nl <= 0) continue;
        if (shadowed(f, p, L, light.directional ? INFINITY : glm::length(to))) {
          s |= 2 << l;
          continue;
        }
        const glm::dvec3 R = 2 * nl * n - L;
        c += light.radiance * (m.diffuse * nl + m.specular * std::pow(std::max(0.0, glm::dot(R, -d)), m.shininess));
      }
      if (unsure) continue;
      state[k] = s;
      colour[k] = c;
    }
  int compared = 0, off = 0;
  std::string first;
  for (int j = 1; j + 1 < H; ++j)
    for (int i = 1; i + 1 < W; ++i) {
      const size_t k = static_cast<size_t>(j) * W + i;
      if (state[k] < 0) continue;
      bool edge = false;  // a neighbour differs in hit, side or shadow: the pixel may blend
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) edge = edge || state[k + dj * W + di] != state[k];
      if (edge) continue;
      ++compared;
      const Codes got = codes_at(image, i, j);
      const Codes want{code_of(colour[k].r), code_of(colour[k].g), code_of(colour[k].b)};
      if (std::abs(got.r - want.r) > 2 || std::abs(got.g - want.g) > 2 || std::abs(got.b - want.b) > 2) {
        if (!off++)
          first = std::to_string(i) + "," + std::to_string(j) + ": " + std::to_string(got.r) + " " + std::to_string(got.g) +
                  " " + std::to_string(got.b) + " for " + std::to_string(want.r) + " " + std::to_string(want.g) + " " +
                  std::to_string(want.b);
      }
    }
  EXPECT_GE(compared, 10) << name;  // intricate surfaces (Barth, gyroid) are mostly edges at 48²
  EXPECT_EQ(off, 0) << name << ": " << off << " of " << compared << " pixels off, first at " << first;
}

// The references of one sample per pixel, one implicit object and no mirror (the others are
// held to their silhouette only: several samples blend, reflections and meshes need more).
INSTANTIATE_TEST_SUITE_P(OneSampleOneObject, ReferenceShading,
                         ::testing::Values("cat_barth_sextic_sturm", "cat_capsule_relaxed_sphere_trace",
                                           "cat_cayley_descartes", "cat_chair_interval", "cat_clebsch_interval",
                                           "cat_ding_dong_march_bisect", "cat_dupin_march_illinois",
                                           "cat_gyroid_interval", "cat_heart_march_toms748", "cat_kummer_sturm",
                                           "cat_rounded_box_sphere_trace", "cat_schwarz_p_adaptive",
                                           "cat_sphere_closed_form", "cat_tanglecube_march_newton",
                                           "float_precision_torus", "lights_two_colours", "ortho_torus"),
                         [](const auto& test) { return std::string(test.param); });


// The normal plane of compare's two sides, against the closed form. The eye is inside a sphere
// of radius 2, which every ray meets from inside (the ray runs along ∇f: the viewer sees −∇f),
// and a ball of radius 0.5 in front of it is seen from outside (+∇f). Both the long-double
// reference and the renderer's film give the unit normal facing the viewer, so compare's normal
// error is an error of the normal, not of the side it is written for (issue 19: 180° where the
// inside of Barth's sextic shows).
TEST(References, NormalsFaceTheViewerInTheReferenceAndTheFilm) {
  const Scene scene = build_scene(parse_scene_text(R"(
[render]
width = 32
height = 24
samples = 1
strategy = "sturm"
[camera]
eye = [0, 0, 0.5]
target = [0, 0, -1]
fov = 90
[[light]]
position = [0, 0, 0.5]
[[object]]
name = "shell"
equation = "x^2 + y^2 + z^2 - 4"
bounds = { sphere = 2.5 }
[[object]]
name = "ball"
equation = "x^2 + y^2 + (z + 1)^2 - 0.25"
bounds = { box = [[-0.6, -0.6, -1.6], [0.6, 0.6, -0.4]] }
)", "normals.toml"));
  const int W = 32, H = 24;
  const ReferenceRender reference = reference_render(scene);
  const RenderResult film = render(scene, RenderOptions{.threads = 1});
  int inside = 0, outside = 0;
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      glm::dvec3 o, d;
      camera_ray(scene.desc.camera, W, H, i, j, o, d);
      // First the ball (centre c, radius 0.5), from outside: the nearer root.
      const glm::dvec3 c(0, 0, -1);
      const double b = glm::dot(o - c, d), disc = b * b - (glm::dot(o - c, o - c) - 0.25);
      glm::dvec3 want;
      if (disc > 1e-3) {  // clear of the ball's silhouette
        want = (o + (-b - std::sqrt(disc)) * d - c) / 0.5;
        ++outside;
      } else if (disc < -1e-3) {  // the shell, from inside: the positive root, normal −p/2
        const double bs = glm::dot(o, d);
        want = -(o + (-bs + std::sqrt(bs * bs - (glm::dot(o, o) - 4))) * d) / 2.0;
        ++inside;
      } else {
        continue;
      }
      ASSERT_LT(glm::dot(want, d), 0) << i << "," << j;
      for (const Film* f : {&reference.film, &film.film}) {
        const auto& n = f->normal(i, j);
        const glm::dvec3 got(n[0], n[1], n[2]);
        EXPECT_LT(glm::length(got - want), 1e-5)
            << (f == &film.film ? "film" : "reference") << " at " << i << "," << j << ": (" << got.x << ", "
            << got.y << ", " << got.z << ") for (" << want.x << ", " << want.y << ", " << want.z << ")";
      }
    }
  EXPECT_GT(inside, W * H / 2);
  EXPECT_GT(outside, 20);
}

}  // namespace
}  // namespace zs
