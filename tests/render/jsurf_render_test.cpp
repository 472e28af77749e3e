// What a .jsurf file renders, against what SURFER computes: the colours of the tutorial sphere
// from SURFER's formula (jsurf's Shader.java, in camera space, written out again here), the
// perspective camera SURFER places, no shadows, a file as SURFER saves it rendering the view of
// the file it came from, and — when the shared data directory has them — the 28 gallery files
// rendering without a warning, the same as their `zeroset import` TOML, and shaded at every hit
// as SURFER's formula says.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <gtest/gtest.h>

#include "core/file.h"
#include "expr/expr.h"
#include "image/srgb8.h"
#include "render/integrator.h"
#include "scene/jsurf.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

#include "../support/jsurf_gallery.h"

namespace zs {
namespace {

constexpr int size = 41;

RenderResult render_jsurf(std::string_view text, int pixels = size, int samples = 1) {
  SceneOverrides o;
  o.width = o.height = pixels;
  o.samples = samples;
  return render(build_scene(parse_jsurf_text(text, "test.jsurf").scene, o));
}

/// The 8-bit codes the PNG of `r` stores at (i, j).
glm::ivec3 codes(const RenderResult& r, int i, int j) {
  const auto& c = r.film.rgba(i, j);
  return {srgb8(c[0]), srgb8(c[1]), srgb8(c[2])};
}

// The tutorial sphere (SURFER's tutorial_kugel.jsurf: its values, rewritten for the test).
constexpr std::string_view sphere = R"(surface_equation=x^2+y^2+z^2-a^2
surface_parameter_a=1.0
scale_factor=0.15144944
camera_type=ORTHOGRAPHIC_CAMERA
camera_height=2.0
camera_transform=1.0 0.0 0.0 -0.0 0.0 1.0 0.0 -0.0 0.0 0.0 1.0 -1.0 0.0 0.0 0.0 1.0
rotation_matrix=0.9995013 -0.026408318 -0.017527938 0.0 0.026248684 0.99961543 -0.009268604 0.0 0.017766709 0.008803782 0.9998084 0.0 0.0 0.0 0.0 1.0
front_material_color=1.0 0.20392157 0.42745098
front_material_ambient_intensity=0.4
front_material_diffuse_intensity=0.8
front_material_specular_intensity=0.5
front_material_shininess=30.0
back_material_color=0.7019608 0.101960786 0.4627451
back_material_ambient_intensity=0.4
back_material_diffuse_intensity=0.8
back_material_specular_intensity=0.5
back_material_shininess=30.0
light_status_0=ON
light_position_0=-100.0 100.0 100.0
light_intensity_0=0.5
light_status_1=ON
light_position_1=100.0 100.0 100.0
light_intensity_1=0.7
light_status_2=ON
light_position_2=0.0 -100.0 100.0
light_intensity_2=0.3
background_color=1.0 1.0 1.0
)";

/// SURFER's colour of the tutorial sphere along the orthographic camera-space ray through
/// (px, py): RayCreator's camera → surface map M = 10^scale · R · translate(0, 0, 1) (the
/// camera SURFER places at distance 1), the first root of |o + t·d|² = 1, the gradient taken to
/// camera space by M⁻¹, and Shader.shade: ambient + Σ over lights with n·l > 0 of
/// (n·l)·colour·diffuse·I + (n·h)^shininess·specular·I, clamped to 1; java.awt.Color rounds
/// c·255 + 0.5 down. Returns −1s on a miss.
glm::ivec3 surfer_sphere(double px, double py) {
  const double m[16] = {0.9995013, -0.026408318, -0.017527938, 0, 0.026248684, 0.99961543,
                        -0.009268604, 0, 0.017766709, 0.008803782, 0.9998084, 0, 0, 0, 0, 1};
  glm::dmat3 r;
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) r[col][row] = m[4 * row + col];  // GLM is column-major
  const double s = std::pow(10.0, 0.15144944);
  const glm::dvec3 o = s * (r * glm::dvec3(px, py, 1)), d = s * (r * glm::dvec3(0, 0, -1));
  const double a = glm::dot(d, d), b = 2 * glm::dot(o, d), c = glm::dot(o, o) - 1;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return glm::ivec3(-1);
  const double t = (-b - std::sqrt(disc)) / (2 * a);
  const glm::dvec3 p = o + t * d;
  const glm::dmat3 inverse = glm::inverse(s * r);
  glm::dvec3 n = glm::normalize(inverse * (2.0 * p));
  glm::dvec3 hit = inverse * p;
  hit.z -= 1;
  const glm::dvec3 v(0, 0, 1);
  glm::dvec3 colour(1.0, 0.20392157, 0.42745098);
  if (glm::dot(n, v) <= 0) {
    colour = {0.7019608, 0.101960786, 0.4627451};
    n = -n;
  }
  glm::dvec3 sum = colour * 0.4;
  const glm::dvec3 lights[3] = {{-100, 100, 100}, {100, 100, 100}, {0, -100, 100}};
  const double intensity[3] = {0.5, 0.7, 0.3};
  for (int k = 0; k < 3; ++k) {
    const glm::dvec3 l = glm::normalize(lights[k] - hit);
    const double lambert = glm::dot(n, l);
    if (!(lambert > 0)) continue;
    const glm::dvec3 h = glm::normalize(l + v);
    sum += lambert * colour * 0.8 * intensity[k] +
           glm::dvec3(std::pow(std::max(0.0, glm::dot(n, h)), 30.0) * 0.5 * intensity[k]);
  }
  glm::ivec3 out;
  for (int k = 0; k < 3; ++k) out[k] = static_cast<int>(std::min(sum[k], 1.0) * 255 + 0.5);
  return out;
}

TEST(JsurfRender, TheTutorialSphereHasSurfersColours) {
  const RenderResult r = render_jsurf(sphere);
  // The camera-space ray of pixel (i, j): the orthographic window of height camera_height = 2.
  auto window = [](int k) { return 2 * (k + 0.5) / size - 1; };
  // The numbers SURFER's formula gives (and the issue measured in SURFER: 162 on the lower side).
  EXPECT_EQ(surfer_sphere(0, 0), glm::ivec3(255, 66, 131));
  EXPECT_EQ(surfer_sphere(0, -window(32)), glm::ivec3(162, 33, 69));
  EXPECT_EQ(codes(r, 20, 20), glm::ivec3(255, 66, 131));  // the centre
  EXPECT_EQ(codes(r, 20, 32), glm::ivec3(162, 33, 69));   // the lower side
  // Every pixel well inside the outline, to one 8-bit level (float against double arithmetic).
  int inside = 0;
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i) {
      const double x = window(i), y = -window(j);
      if (std::hypot(x, y) > 0.68) continue;  // the outline is at 1/10^0.1514 ≈ 0.706
      const glm::ivec3 expect = surfer_sphere(x, y);
      const glm::ivec3 got = codes(r, i, j);
      // They agree exactly here; one level allows for Java's float arithmetic.
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], expect[c], 1) << i << "," << j << " " << c;
      ++inside;
    }
  EXPECT_GT(inside, 600);
  // Outside the outline: the white background, as it is written.
  EXPECT_EQ(codes(r, 0, 0), glm::ivec3(255, 255, 255));
}

// SURFER puts the perspective camera at 1/sin(fov/2) clip radii from the centre, whatever the
// file's camera_transform says: a sphere of radius 0.5 in the unit clip sphere, seen from 2 with
// fov 60°, has its outline at tan(asin(0.5/2))/tan(30°) ≈ 0.4472 of the half-height.
TEST(JsurfRender, ThePerspectiveCameraIsWhereSurferPutsIt) {
  const RenderResult r = render_jsurf(
      "surface_equation=x^2+y^2+z^2-0.25\ncamera_type=PERSPECTIVE_CAMERA\ncamera_fov_y=60\n"
      "camera_transform=1 0 0 0  0 1 0 0  0 0 1 -1  0 0 0 1\nlight_status_0=ON\n"
      "light_position_0=0 0 0\n");
  const double outline = std::tan(std::asin(0.25)) / std::tan(M_PI / 6);
  int hits = 0;
  for (int j = 0; j < size; ++j) {
    const double fy = 1 - 2 * (j + 0.5) / size;
    const float alpha = r.film.rgba(size / 2, j)[3];
    if (std::abs(fy) < outline - 1.0 / size) {
      EXPECT_EQ(alpha, 1.0f) << j;
    }
    if (std::abs(fy) > outline + 1.0 / size) {
      EXPECT_EQ(alpha, 0.0f) << j;
    }
    hits += alpha == 1.0f;
  }
  EXPECT_GE(hits, 17);
}

TEST(JsurfRender, NoShadowsAsInSurfer) {
  const Scene scene = build_scene(parse_jsurf_text(sphere, "test.jsurf").scene);
  for (const Light& l : scene.lights) EXPECT_FALSE(l.shadows);
  EXPECT_EQ(render_jsurf(sphere, 9).stats.shadow_rays, 0u);
}

// SURFER's RenderArea.store adds surface_transform_matrix (10^scale_factor · I),
// transform_matrix (the rotation), the camera's transform, `transform` and `surface_transform`
// to the keys it read; its loader reads the rotation and the scale factor again and nothing of
// the rest. The saved file renders the picture of the one it came from, pixel for pixel.
TEST(JsurfRender, AFileAsSurferSavesItRendersTheSameView) {
  const double s = std::pow(10.0, 0.15144944);
  const std::string saved =
      std::string(sphere) +
      "surface_transform_matrix=" + std::to_string(s) + " 0 0 0 0 " + std::to_string(s) +
      " 0 0 0 0 " + std::to_string(s) + " 0 0 0 0 1\n"
      "transform_matrix=0.9995013 -0.026408318 -0.017527938 0.0 0.026248684 0.99961543 "
      "-0.009268604 0.0 0.017766709 0.008803782 0.9998084 0.0 0.0 0.0 0.0 1.0\n"
      "transform=1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n"
      "surface_transform=1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n";
  const JsurfScene reopened = parse_jsurf_text(saved, "saved.jsurf");
  EXPECT_TRUE(reopened.warnings.empty()) << reopened.warnings.front().to_string();
  const RenderResult a = render_jsurf(sphere, 24, 4), b = render_jsurf(saved, 24, 4);
  for (int j = 0; j < 24; ++j)
    for (int i = 0; i < 24; ++i) ASSERT_EQ(a.film.rgba(i, j), b.film.rgba(i, j)) << i << "," << j;
}

// The 28 gallery files of IMAGINARY/jsurf's examples/ (Apache-2.0), committed under
// tests/scene/jsurf_gallery (its README: where they come from, the licence). Each renders
// without a warning, and its `zeroset import` TOML renders the same picture.
TEST(JsurfGallery, EveryRealFileRendersAsItsImportedToml) {
  const auto gallery = testing_support::jsurf_gallery_files();
  int files = 0;
  SceneOverrides small;
  small.width = small.height = 20;
  small.samples = 1;
  for (const std::filesystem::path& path : gallery) {
    ++files;
    SCOPED_TRACE(path.string());
    try {
      const JsurfScene j = read_jsurf(path.string());
      for (const JsurfWarning& w : j.warnings) ADD_FAILURE() << w.to_string();
      const Scene scene = build_scene(j.scene, small);
      for (const std::string& w : scene.warnings) ADD_FAILURE() << w;
      const Scene imported =
          build_scene(parse_scene_text(scene_to_toml(j.scene, path.string()), "t.toml"), small);
      const RenderResult a = render(scene), b = render(imported);
      int hits = 0;
      for (int y = 0; y < 20; ++y)
        for (int x = 0; x < 20; ++x) {
          ASSERT_EQ(a.film.rgba(x, y), b.film.rgba(x, y)) << x << "," << y;
          hits += a.film.rgba(x, y)[3] > 0;
        }
      EXPECT_GT(hits, 0);  // every gallery surface is in view
    } catch (const Error& e) {
      ADD_FAILURE() << e.report();
    }
  }
  EXPECT_EQ(files, 28);
}

// SURFER's shading (Shader.java, as surfer_sphere above) recomputed at each of zeroset's hits in
// every gallery file — the hit from the depth plane, the normal from the normal plane, the side
// from the sign of f across the surface — gives the 8-bit colours zeroset wrote: the lit colours
// of any gallery surface are SURFER's, given the same geometry.
TEST(JsurfGallery, EveryRealFileIsShadedWithSurfersFormula) {
  const auto gallery = testing_support::jsurf_gallery_files();
  constexpr int n = 48;
  SceneOverrides small;
  small.width = small.height = n;
  small.samples = 1;
  int files = 0;
  for (const std::filesystem::path& path : gallery) {
    ++files;
    SCOPED_TRACE(path.string());
    const JsurfScene j = read_jsurf(path.string());
    const Scene scene = build_scene(j.scene, small);
    const RenderResult r = render(scene);
    const CameraDesc& c = j.scene.camera;
    ASSERT_TRUE(c.orthographic);
    const ObjectDesc& o = j.scene.objects[0];
    expr::Params params;
    for (const auto& [k, v] : o.params) params[k] = v.value;
    const expr::Tape f = expr::compile(o.equation.value, o.equation.loc, params);
    const MaterialDesc& front = j.scene.materials.at("front");
    const MaterialDesc& back = j.scene.materials.at("back");
    // The camera of docs/architecture.md §4.
    const glm::dvec3 w = glm::normalize(c.eye - c.target);
    const glm::dvec3 u = glm::normalize(glm::cross(c.up, w));
    const glm::dvec3 v = glm::cross(w, u);
    const double delta = 1e-6 * o.bounds.radius;
    int lit = 0, off_by_one = 0;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        if (r.film.rgba(x, y)[3] != 1.0f) continue;
        const double fx = (2 * (x + 0.5) / n - 1) * c.height / 2;
        const double fy = (1 - 2 * (y + 0.5) / n) * c.height / 2;
        const glm::dvec3 p = c.eye + fx * u + fy * v - static_cast<double>(r.film.depth(x, y)) * w;
        const auto& nf = r.film.normal(x, y);
        const glm::dvec3 normal = glm::normalize(glm::dvec3(nf[0], nf[1], nf[2]));
        const glm::dvec3 a = p + delta * normal, b = p - delta * normal;
        const double across = f.eval(a.x, a.y, a.z) - f.eval(b.x, b.y, b.z);
        if (!(std::abs(across) > 1e-9 * delta)) continue;  // a node: no side to tell
        const MaterialDesc& m = across > 0 ? front : back;  // ∇f toward the viewer: front
        glm::dvec3 sum = *m.ambient;
        for (const LightDesc& l : j.scene.lights) {
          const glm::dvec3 to_light = glm::normalize(l.position - p);
          const double lambert = glm::dot(normal, to_light);
          if (!(lambert > 0)) continue;
          const glm::dvec3 h = glm::normalize(to_light + w);
          sum += l.intensity * l.color *
                 (lambert * m.diffuse +
                  m.specular * std::pow(std::max(0.0, glm::dot(normal, h)), m.shininess));
        }
        const glm::ivec3 got = codes(r, x, y);
        for (int k = 0; k < 3; ++k) {
          const int expect = static_cast<int>(std::min(sum[k], 1.0) * 255 + 0.5);
          EXPECT_NEAR(got[k], expect, 1) << x << "," << y;
          off_by_one += got[k] != expect;
        }
        ++lit;
      }
    EXPECT_GT(lit, 20);  // the thinnest (tutorial_kreis, a thin tube) shows 44
    EXPECT_LT(off_by_one, lit / 50 + 1) << "one level off, of " << lit << " pixels";
  }
  EXPECT_EQ(files, 28);
}

}  // namespace
}  // namespace zs
