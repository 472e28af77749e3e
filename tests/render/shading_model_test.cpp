// Shading models, the shadows switch and display-value shading against closed forms on a unit
// sphere seen orthographically along −z, one sample per pixel at its centre (docs/architecture.md
// §4 written out again here): the hit of pixel (i, j) is (x, y, √(1 − x² − y²)) and its normal
// the same vector, so every term of the colour has a closed form.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "core/error.h"
#include "image/image_io.h"
#include "render/integrator.h"
#include "scene/scene.h"
#include "scene/scene_file.h"
#include "scene/shading_model.h"

namespace zs {
namespace {

constexpr int size = 41;
constexpr double view_height = 2.5;

/// The camera's pixel centre (i, j) on the view plane (orthographic, looking down −z, up +y).
glm::dvec2 pixel_centre(int i, int j) {
  return {(2 * (i + 0.5) / size - 1) * view_height / 2, (1 - 2 * (j + 0.5) / size) * view_height / 2};
}

glm::dvec3 sphere_normal(int i, int j) {
  const glm::dvec2 p = pixel_centre(i, j);
  return {p.x, p.y, std::sqrt(1 - p.x * p.x - p.y * p.y)};
}

glm::dvec3 rgb(const RenderResult& r, int i, int j) {
  const auto& c = r.film.rgba(i, j);
  return {c[0], c[1], c[2]};
}

/// A unit sphere in front of the camera; `extra` adds to the scene (lights, objects, …) and
/// `render_keys` to [render].
RenderResult render_sphere(const std::string& material, const std::string& extra,
                           const std::string& render_keys = "",
                           const RenderOptions& options = {}, int samples = 1) {
  const std::string text = "[render]\nwidth = " + std::to_string(size) + "\nheight = " +
                           std::to_string(size) + "\nsamples = " + std::to_string(samples) +
                           "\nbackground = [0, 0, 0]\n" +
                           render_keys +
                           "\n[camera]\neye = [0, 0, 5]\nprojection = \"orthographic\"\n"
                           "height = " + std::to_string(view_height) + "\n"
                           "[material.m]\n" + material +
                           "\n[[object]]\nequation = \"x^2 + y^2 + z^2 - 1\"\n"
                           "bounds = { sphere = 1.2 }\nstrategy = \"closed-form\"\n"
                           "material = \"m\"\n" + extra;
  return render(build_scene(parse_scene_text(text, "sphere.toml")), options);
}

const char* material_keys = "diffuse = [0.5, 0.25, 0.125]\nambient = [0.05, 0.1, 0.02]\n"
                            "specular = [0.3, 0.3, 0.3]\nshininess = 12\n";
const glm::dvec3 diffuse(0.5, 0.25, 0.125), ambient(0.05, 0.1, 0.02);
constexpr double specular = 0.3, shininess = 12;

// A light along the view (shining along −z) puts l = v = +z: Phong's r·v = 2n_z² − 1 and
// Blinn–Phong's h = +z, n·h = n_z. Off the axis the two differ: at n_z = 0.9, Phong gives
// 0.62^12 ≈ 3e-3, Blinn–Phong 0.9^12 ≈ 0.28.
TEST(ShadingModel, PhongAndBlinnPhongOnASphereLitAlongTheView) {
  const std::string light = "[[light]]\ndirection = [0, 0, -1]\nintensity = 0.8\n";
  const RenderResult phong = render_sphere(material_keys, light);
  const RenderResult blinn =
      render_sphere(std::string(material_keys) + "model = \"blinn-phong\"\n", light);
  int checked = 0;
  for (int j = 0; j < size; j += 3)
    for (int i = 0; i < size; i += 3) {
      const glm::dvec2 p = pixel_centre(i, j);
      if (p.x * p.x + p.y * p.y > 0.95) continue;  // keep clear of the silhouette
      const glm::dvec3 n = sphere_normal(i, j);
      const double r_dot_v = std::max(0.0, 2 * n.z * n.z - 1);
      const glm::dvec3 expect_phong =
          ambient + 0.8 * (diffuse * n.z + glm::dvec3(specular * std::pow(r_dot_v, shininess)));
      const glm::dvec3 expect_blinn =
          ambient + 0.8 * (diffuse * n.z + glm::dvec3(specular * std::pow(n.z, shininess)));
      for (int c = 0; c < 3; ++c) {
        // The film is float; the normal comes from ∇f at a root good to ~1e-12.
        EXPECT_NEAR(rgb(phong, i, j)[c], expect_phong[c], 2e-6) << i << "," << j;
        EXPECT_NEAR(rgb(blinn, i, j)[c], expect_blinn[c], 2e-6) << i << "," << j;
      }
      ++checked;
    }
  EXPECT_GT(checked, 80);
}

TEST(ShadingModel, TheTwoLobesInThePlaneOfIncidence) {
  // n = +z, l at α from n, v at β on the other side: the mirror direction r is at α, so
  // r·v = cos(α − β); h bisects l and v, at (α − β)/2 from n.
  const double a = 0.7, b = 0.3;
  const glm::dvec3 n(0, 0, 1), l(std::sin(a), 0, std::cos(a)), v(-std::sin(b), 0, std::cos(b));
  EXPECT_NEAR(phong_model().specular(n, l, v, glm::dot(n, l), 20), std::pow(std::cos(a - b), 20),
              1e-14);
  EXPECT_NEAR(blinn_phong_model().specular(n, l, v, glm::dot(n, l), 20),
              std::pow(std::cos((a - b) / 2), 20), 1e-14);
  EXPECT_EQ(find_shading_model("blinn-phong"), &blinn_phong_model());
  EXPECT_EQ(find_shading_model("phong"), &phong_model());
  EXPECT_EQ(find_shading_model("gouraud"), nullptr);
  EXPECT_EQ(shading_models().front(), &phong_model());  // the default comes first
}

// A small sphere off the picture, between the light and the big sphere, shadows the point of
// the big sphere whose normal points at the light: ambient only with shadows, the full light
// term without them — switched off for the scene or for the one light.
// The lobes' power by squaring for a whole exponent: within its stated rounding of x^y
// (computed in long double), exact where every product is (powers of two), and libm's pow for
// any other exponent.
TEST(ShadingModel, LobePowerIsXToTheYWithinItsRounding) {
  constexpr double u = std::numeric_limits<double>::epsilon() / 2;
  for (int y = 1; y <= 256; ++y) {
    const double allowed = 2 * y * u;  // the stated ≈ y·u, with room for the products' own
    for (double x : {1.0, 0.999, 0.97, 0.83, 0.5, 0.31, 0.0625}) {
      const long double want = std::pow(static_cast<long double>(x), static_cast<long double>(y));
      if (want < 1e-300L) continue;  // subnormal: neither keeps a relative error
      const double got = lobe_power(x, y);
      EXPECT_LE(std::abs(static_cast<long double>(got) - want) / want, allowed) << x << "^" << y;
    }
  }
  EXPECT_EQ(lobe_power(0.5, 40), std::ldexp(1.0, -40));
  EXPECT_EQ(lobe_power(1.0, 256), 1.0);
  for (double y : {0.5, 2.5, 40.25, 300.0, 1e-3})
    EXPECT_EQ(lobe_power(0.83, y), std::pow(0.83, y)) << y;
}

TEST(ShadingModel, ShadowsSwitchForTheSceneAndPerLight) {
  const glm::dvec3 to_light = glm::normalize(glm::dvec3(1, 0, 1));
  const std::string blocker =
      "[[object]]\nequation = \"(x - 2.4)^2 + y^2 + (z - 2.4)^2 - 0.25\"\n"
      "bounds = { sphere = 3.8 }\nstrategy = \"closed-form\"\nmaterial = \"m\"\n";
  auto light = [](const std::string& more) {
    return "[[light]]\ndirection = [-1, 0, -1]\n" + more;
  };
  const RenderResult shadowed = render_sphere(material_keys, light("") + blocker);
  const RenderResult no_shadows = render_sphere(material_keys, light("") + blocker, "shadows = false\n");
  const RenderResult light_off = render_sphere(material_keys, light("shadows = false\n") + blocker);
  // The same through shade() (a packet's hits shaded lane by lane) as through packet shading.
  RenderOptions one_by_one;
  one_by_one.packet_shadows = PacketShading::off;
  const RenderResult light_off_scalar =
      render_sphere(material_keys, light("shadows = false\n") + blocker, "", one_by_one);
  const RenderResult shadowed_scalar = render_sphere(material_keys, light("") + blocker, "", one_by_one);
  // The pixel whose centre is nearest x = 1/√2, y = 0.
  const int j = size / 2;
  const int i = static_cast<int>(std::lround((std::sqrt(0.5) / view_height + 0.5) * size - 0.5));
  const glm::dvec3 n = sphere_normal(i, j);
  const double n_dot_l = glm::dot(n, to_light);
  const glm::dvec3 r = 2 * n_dot_l * n - to_light;
  const glm::dvec3 lit =
      ambient + diffuse * n_dot_l + glm::dvec3(specular * std::pow(std::max(0.0, r.z), shininess));
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(rgb(shadowed, i, j)[c], ambient[c], 1e-7);
    EXPECT_NEAR(rgb(no_shadows, i, j)[c], lit[c], 2e-6);
    EXPECT_NEAR(rgb(light_off, i, j)[c], lit[c], 2e-6);
    EXPECT_NEAR(rgb(light_off_scalar, i, j)[c], lit[c], 2e-6);
    EXPECT_NEAR(rgb(shadowed_scalar, i, j)[c], ambient[c], 1e-7);
  }
  EXPECT_GT(shadowed.stats.shadow_rays, 0u);
  EXPECT_EQ(no_shadows.stats.shadow_rays, 0u);
  EXPECT_EQ(light_off.stats.shadow_rays, 0u);
  // No shadow pencils (render/coherent_shadow) are built for a light that casts no shadows.
  EXPECT_GT(shadowed.stats.shadow_pencils, 0u);
  EXPECT_EQ(no_shadows.stats.shadow_pencils, 0u);
  EXPECT_EQ(light_off.stats.shadow_pencils, 0u);
}

// In display values the sum is clamped to 1 and is the value the image shows: the film (linear)
// holds its decoding, which the sRGB encoder turns back into it.
TEST(ShadingModel, DisplayValuesAreClampedAndWrittenAsTheyAre) {
  const std::string light = "[[light]]\ndirection = [0, 0, -1]\nintensity = 0.8\n";
  const std::string bright = "diffuse = [1.2, 0.25, 0.125]\nambient = [0.05, 0.1, 0.02]\n"
                             "specular = [0.3, 0.3, 0.3]\nshininess = 12\n";
  const RenderResult display = render_sphere(bright, light, "shading_space = \"display\"\n");
  const RenderResult linear = render_sphere(bright, light);
  const glm::dvec3 d(1.2, 0.25, 0.125);
  int clamped = 0;
  for (int j = 0; j < size; j += 4)
    for (int i = 0; i < size; i += 4) {
      const glm::dvec2 p = pixel_centre(i, j);
      if (p.x * p.x + p.y * p.y > 0.95) continue;
      const glm::dvec3 n = sphere_normal(i, j);
      const double r_dot_v = std::max(0.0, 2 * n.z * n.z - 1);
      const glm::dvec3 sum =
          ambient + 0.8 * (d * n.z + glm::dvec3(specular * std::pow(r_dot_v, shininess)));
      for (int c = 0; c < 3; ++c) {
        const double shown = std::min(sum[c], 1.0);
        if (sum[c] > 1) ++clamped;
        EXPECT_NEAR(srgb_encode(static_cast<float>(rgb(display, i, j)[c])), shown, 2e-6);
        EXPECT_NEAR(rgb(linear, i, j)[c], sum[c], 2e-6);  // unclamped in linear light
      }
    }
  EXPECT_GT(clamped, 0);
  // The background is a display value too: 0 stays 0.
  EXPECT_EQ(display.film.rgba(0, 0)[0], 0.0f);

  // Each sample is clamped before the pixel averages them (SURFER's Shader clamps each): with
  // every lit sample above 1, a silhouette pixel shows exactly the fraction of its samples that
  // hit (the film's alpha), over the black background.
  const RenderResult edges =
      render_sphere("ambient = [2, 2, 2]\n", light, "shading_space = \"display\"\n", {}, 4);
  int partial = 0;
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i) {
      const auto& c = edges.film.rgba(i, j);
      if (c[3] > 0 && c[3] < 1) ++partial;
      EXPECT_NEAR(srgb_encode(c[0]), c[3], 2e-6) << i << "," << j;
    }
  EXPECT_GT(partial, 20);
}

/// "line:column message" of an error.
std::string fmt_loc(const Error& e) {
  return std::to_string(e.loc().line) + ":" + std::to_string(e.loc().column) + " " + e.message();
}

TEST(ShadingModel, UnknownModelAndShadingSpaceAreLocated) {
  auto error_of = [](const std::string& text) {
    try {
      parse_scene_text(text, "bad.toml");
    } catch (const Error& e) {
      return fmt_loc(e);
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of("[material.m]\nmodel = \"blinn_phong\"\n"),
            "2:9 unknown shading model 'blinn_phong' (did you mean 'blinn-phong'?): use phong, "
            "blinn-phong");
  EXPECT_EQ(error_of("[render]\nshading_space = \"srgb\"\n"),
            "2:17 unknown shading_space 'srgb': use linear or display");
  EXPECT_EQ(error_of("[render]\nshadows = 0\n"), "2:11 expected true or false for 'shadows', got integer");
  EXPECT_EQ(error_of("[[light]]\nposition = [1, 2, 3]\nshadows = \"no\"\n"),
            "3:11 expected true or false for 'shadows', got string");
}

}  // namespace
}  // namespace zs
