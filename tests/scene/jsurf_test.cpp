// Tests for scene/jsurf: .jsurf texts written here from the format's description (SURFER's
// RenderArea.load and store, jsurf's Camera/Material/LightSource and the Java properties syntax)
// parse into the expected SceneDesc; unknown keys warn; malformed lines and values are located
// errors; the TOML written by scene_to_toml reads back to the same values; and, when present,
// the 28 SURFER gallery files all import. What the scenes render is tests/render/jsurf_render_test.
#include "scene/jsurf.h"

#include <cmath>
#include <filesystem>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "core/error.h"
#include "expr/expr.h"
#include "scene/scene_file.h"

#include "../support/jsurf_gallery.h"

namespace zs {
namespace {

const std::string path = "test.jsurf";

JsurfScene parse(std::string_view text) { return parse_jsurf_text(text, path); }

void expect_error(std::string_view text, const std::string& part, int line, int column) {
  try {
    parse(text);
    ADD_FAILURE() << "no error; expected '" << part << "' at " << line << ":" << column;
  } catch (const Error& e) {
    EXPECT_NE(e.message().find(part), std::string::npos) << e.message();
    EXPECT_EQ(e.loc().file, path);
    EXPECT_EQ(e.loc().line, line) << e.report();
    EXPECT_EQ(e.loc().column, column) << e.report();
    EXPECT_EQ(e.kind(), ErrorKind::input);
  }
}

void expect_near(const glm::dvec3& v, const glm::dvec3& w, double tol = 1e-9) {
  EXPECT_NEAR(v.x, w.x, tol);
  EXPECT_NEAR(v.y, w.y, tol);
  EXPECT_NEAR(v.z, w.z, tol);
}

/// SURFER's perspective camera distance in clip-sphere radii (RenderArea.setOptimalCameraDistance,
/// in float).
double surfer_distance(double fov_degrees) {
  return static_cast<float>(1.0 / std::sin(fov_degrees / 2 * M_PI / 180));
}

TEST(Properties, SeparatorsCommentsEscapesAndContinuations) {
  const auto props = parse_properties(
      "# a comment\n"
      "! another\n"
      "\n"
      "one=1\n"
      "  two : 2\n"
      "three 3\n"
      "key\\:with\\=odd\\ chars = v\\tx\\u0041\n"
      "long = first \\\n"
      "       second\n"
      "even = ends in two \\\\\n"
      "empty\n",
      path);
  ASSERT_EQ(props.size(), 7u);
  EXPECT_EQ(props[0].key, "one");
  EXPECT_EQ(props[0].value, "1");
  EXPECT_EQ(props[0].key_loc.line, 4);
  EXPECT_EQ(props[0].value_loc.column, 5);
  EXPECT_EQ(props[1].key, "two");
  EXPECT_EQ(props[1].value, "2");
  EXPECT_EQ(props[1].key_loc.column, 3);
  EXPECT_EQ(props[1].value_loc.column, 9);
  EXPECT_EQ(props[2].key, "three");
  EXPECT_EQ(props[2].value, "3");
  EXPECT_EQ(props[3].key, "key:with=odd chars");
  EXPECT_EQ(props[3].value, "v\txA");
  EXPECT_EQ(props[4].key, "long");
  EXPECT_EQ(props[4].value, "first second");  // the continuation's leading blanks are dropped
  // "second" starts on line 9, column 8.
  EXPECT_EQ(props[4].value_char_locs[6].line, 9);
  EXPECT_EQ(props[4].value_char_locs[6].column, 8);
  EXPECT_EQ(props[5].value, "ends in two \\");  // an even run of backslashes does not continue
  EXPECT_EQ(props[6].key, "empty");
  EXPECT_EQ(props[6].value, "");
}

TEST(Properties, CrLfAndCommentsAreNotContinued) {
  const auto props = parse_properties("a=1\r\n# comment \\\r\nb=2\rc=3", path);
  ASSERT_EQ(props.size(), 3u);
  EXPECT_EQ(props[1].key, "b");
  EXPECT_EQ(props[1].key_loc.line, 3);
  EXPECT_EQ(props[2].key, "c");
  EXPECT_EQ(props[2].key_loc.line, 4);
}

TEST(Properties, MalformedUnicodeEscapeIsLocated) {
  try {
    parse_properties("a=1\nkey = ab\\u12G4\n", path);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.loc().line, 2);
    EXPECT_EQ(e.loc().column, 9);
  }
}

constexpr std::string_view full = R"(#jSurfer surface description
surface_equation=x^2+y^2+z^2-a^2 + b*x
surface_parameter_a=0.5
surface_parameter_b=2
scale_factor=0.30103
camera_type=PERSPECTIVE_CAMERA
camera_fov_y=45.0
camera_height=3.0
camera_transform=1.0 0.0 0.0 -0.0 0.0 1.0 0.0 -0.0 0.0 0.0 1.0 -1.0 0.0 0.0 0.0 1.0
rotation_matrix=1 0 0 0  0 1 0 0  0 0 1 0  0 0 0 1
front_material_color=1.0 0.5 0.0
front_material_ambient_intensity=0.4
front_material_diffuse_intensity=0.8
front_material_specular_iIntensity=0.5
front_material_shininess=30.0
back_material_color=0.0 0.0 1.0
back_material_ambient_intensity=0.2
back_material_diffuse_intensity=0.6
back_material_specular_intensity=0.25
back_material_shininess=10.0
light_status_0=ON
light_position_0=-100.0 100.0 100.0
light_color_0=1.0 1.0 1.0
light_intensity_0=0.5
light_status_1=OFF
light_position_1=100.0 100.0 100.0
light_status_2=ON
light_position_2=0.0 0.0 0.0
light_intensity_2=0.25
background_color=0.0 0.0 0.0
)";

TEST(Jsurf, FullFileMapsEveryKey) {
  const JsurfScene j = parse(full);
  EXPECT_TRUE(j.warnings.empty()) << j.warnings.front().to_string();
  const SceneDesc& s = j.scene;
  ASSERT_EQ(s.objects.size(), 1u);
  const ObjectDesc& o = s.objects[0];
  EXPECT_EQ(o.name, "test");
  EXPECT_EQ(o.equation.value, "x^2+y^2+z^2-a^2 + b*x");
  EXPECT_EQ(o.equation.loc.line, 2);
  EXPECT_EQ(o.equation.loc.column, 18);
  ASSERT_EQ(o.params.size(), 2u);
  EXPECT_DOUBLE_EQ(o.params.at("a").value, 0.5);
  EXPECT_DOUBLE_EQ(o.params.at("b").value, 2);
  EXPECT_EQ(o.params.at("a").loc.line, 3);
  // scale_factor → clip sphere radius 10^scale_factor.
  EXPECT_EQ(o.bounds.kind, BoundsDesc::Kind::sphere);
  EXPECT_NEAR(o.bounds.radius, std::pow(10.0, 0.30103), 1e-12);
  ASSERT_TRUE(o.strategy);
  EXPECT_EQ(o.strategy->name.value, "descartes");
  ASSERT_TRUE(o.material);
  EXPECT_EQ(o.material->value, "front");

  // Camera: SURFER ignores camera_transform and puts the perspective eye at d = 1/sin(fov/2)
  // clip radii from the centre; scaled by R = 10^0.30103 ≈ 2, the eye sits at (0, 0, d·R)
  // looking at the origin, up +y.
  const double r = o.bounds.radius;
  const double d = surfer_distance(45);
  EXPECT_NEAR(d, 2.6131259, 1e-6);
  EXPECT_FALSE(s.camera.orthographic);
  EXPECT_DOUBLE_EQ(s.camera.fov, 45);
  expect_near(s.camera.eye, {0, 0, d * r});
  expect_near(glm::normalize(s.camera.target - s.camera.eye), {0, 0, -1});
  expect_near(s.camera.up, {0, 1, 0});
  EXPECT_NEAR(s.camera.height, 3 * r, 1e-9);

  // Materials, both spellings of the specular intensity; colours as written (display values),
  // Blinn–Phong as SURFER's Shader.
  const MaterialDesc& front = s.materials.at("front");
  const MaterialDesc& back = s.materials.at("back");
  ASSERT_TRUE(front.back);
  EXPECT_EQ(front.back->value, "back");
  expect_near(front.diffuse, glm::dvec3(1, 0.5, 0) * 0.8);
  ASSERT_TRUE(front.ambient);
  expect_near(*front.ambient, glm::dvec3(1, 0.5, 0) * 0.4);
  // specular_iIntensity, as SURFER's gallery files spell it, is taken (scene/jsurf.cpp: SURFER
  // shows these files with that value).
  expect_near(front.specular, glm::dvec3(0.5));
  EXPECT_DOUBLE_EQ(front.shininess, 30);
  EXPECT_EQ(front.model.value, "blinn-phong");
  EXPECT_EQ(back.model.value, "blinn-phong");
  expect_near(back.diffuse, {0, 0, 0.6});
  expect_near(*back.ambient, {0, 0, 0.4});  // SURFER scales it by the front's ambient intensity
  expect_near(back.specular, glm::dvec3(0.25));
  EXPECT_DOUBLE_EQ(back.shininess, 10);

  // Lights: the ON ones, positions carried from camera space into the world.
  ASSERT_EQ(s.lights.size(), 2u);
  expect_near(s.lights[0].position, glm::dvec3(-100, 100, 100 + d) * r, 1e-6);
  EXPECT_DOUBLE_EQ(s.lights[0].intensity, 0.5);
  expect_near(s.lights[0].color, {1, 1, 1});
  expect_near(s.lights[1].position, {0, 0, d * r});
  EXPECT_DOUBLE_EQ(s.lights[1].intensity, 0.25);
  expect_near(s.render.background, {0, 0, 0});
  // SURFER's shading: display values, no shadows.
  EXPECT_EQ(s.render.shading_space, RenderDesc::ShadingSpace::display);
  EXPECT_FALSE(s.render.shadows);
}

TEST(Jsurf, DefaultsFollowJsurf) {
  const JsurfScene j = parse("surface_equation=x^2+y^2+z^2-1\nlight_status_0=ON\n");
  const SceneDesc& s = j.scene;
  EXPECT_TRUE(s.camera.orthographic);  // Camera.java: orthographic, height 2
  EXPECT_NEAR(s.camera.height, 2, 1e-12);
  EXPECT_DOUBLE_EQ(s.objects[0].bounds.radius, 1);  // scale_factor 0
  const MaterialDesc& front = s.materials.at("front");
  expect_near(front.specular, glm::dvec3(0.9));  // Material.java's defaults
  EXPECT_DOUBLE_EQ(front.shininess, 1);
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_DOUBLE_EQ(s.lights[0].intensity, 1);
}

TEST(Jsurf, RotationMatrixTurnsTheView) {
  // Rows of a rotation taking camera-space +z to world +x: the eye moves to the +x axis.
  const JsurfScene j = parse(
      "surface_equation=x\n"
      "camera_transform=1 0 0 0  0 1 0 0  0 0 1 -1  0 0 0 1\n"
      "rotation_matrix=0 0 1 0  0 1 0 0  -1 0 0 0  0 0 0 1\n");
  const CameraDesc& c = j.scene.camera;
  expect_near(glm::normalize(c.target - c.eye), {-1, 0, 0});
  expect_near(c.up, {0, 1, 0});
  EXPECT_GT(c.eye.x, 1.0);  // orthographic: moved back, clear of the unit clip sphere
}

// SURFER's RenderArea.store writes FileFormat.save's keys — surface_transform_matrix =
// 10^scale_factor · I, transform_matrix = the rotation, the camera's transform — and `transform`
// and `surface_transform`; RenderArea.load reads rotation_matrix and scale_factor only. So the
// saved file is the same scene as the one it was saved from, whatever those keys hold.
void expect_same(const SceneDesc& a, const SceneDesc& b);

constexpr std::string_view gallery_like = R"(surface_equation=x^2+y^2+z^2-a^2
surface_parameter_a=1.0
scale_factor=0.30103
camera_type=ORTHOGRAPHIC_CAMERA
camera_height=2.0
camera_transform=1.0 0.0 0.0 -0.0 0.0 1.0 0.0 -0.0 0.0 0.0 1.0 -1.0 0.0 0.0 0.0 1.0
rotation_matrix=1 0 0 0  0 0.8 -0.6 0  0 0.6 0.8 0  0 0 0 1
light_status_0=ON
light_position_0=-100.0 100.0 100.0
background_color=1.0 1.0 1.0
)";

TEST(Jsurf, FilesSurferSavesAreTheSceneTheyWereSavedFrom) {
  const std::string saved = std::string(gallery_like) +
                            "surface_transform_matrix=2.0 0 0 0  0 2.0 0 0  0 0 2.0 0  0 0 0 1\n"
                            "transform_matrix=1 0 0 0  0 0.8 -0.6 0  0 0.6 0.8 0  0 0 0 1\n"
                            "transform=1 0 0 0  0 1 0 0  0 0 1 0  0 0 0 1\n"
                            "surface_transform=1 0 0 0  0 1 0 0  0 0 1 0  0 0 0 1\n";
  const JsurfScene original = parse(gallery_like);
  const JsurfScene reopened = parse(saved);
  for (const JsurfWarning& w : reopened.warnings) ADD_FAILURE() << w.to_string();
  expect_same(original.scene, reopened.scene);
  // Once, not twice: the eye is the rotation's image of +z (times the clip radius 2).
  const glm::dvec3 view = glm::normalize(original.scene.camera.target - original.scene.camera.eye);
  expect_near(view, -glm::dvec3(0, -0.6, 0.8));
  expect_near(original.scene.camera.up, {0, 0.8, 0.6});
  // A malformed ignored matrix is still an error at its value.
  expect_error(std::string(gallery_like) + "transform=1 0 0\n", "expected 16 numbers", 11, 15);
}

TEST(Jsurf, UnknownKeyIsAWarningNotAFailure) {
  const JsurfScene j = parse("surface_equation=x^2-y\nscale_factr=1\nfoo=bar\n");
  ASSERT_EQ(j.warnings.size(), 3u);  // two unknown keys, and no light is on
  bool typo = false, foo = false;
  for (const JsurfWarning& w : j.warnings) {
    if (w.message.find("'scale_factr'") != std::string::npos) {
      typo = true;
      EXPECT_NE(w.message.find("did you mean 'scale_factor'"), std::string::npos) << w.message;
      EXPECT_EQ(w.loc.line, 2);
      EXPECT_EQ(w.loc.column, 1);
      EXPECT_EQ(w.to_string().rfind("test.jsurf:2:1: warning: ", 0), 0u) << w.to_string();
    }
    if (w.message.find("'foo'") != std::string::npos) foo = true;
  }
  EXPECT_TRUE(typo);
  EXPECT_TRUE(foo);
  // No light ON: one dark light, so that zeroset does not add its default two.
  ASSERT_EQ(j.scene.lights.size(), 1u);
  EXPECT_EQ(j.scene.lights[0].intensity, 0);
}

TEST(Jsurf, ReservedParameterNamesAreRenamed) {
  const JsurfScene j = parse("surface_equation=x^2+y^2-pi*sin(2)\nsurface_parameter_pi=0.25\n");
  const ObjectDesc& o = j.scene.objects[0];
  EXPECT_EQ(o.equation.value, "x^2+y^2-pi_*sin(2)");
  EXPECT_DOUBLE_EQ(o.params.at("pi_").value, 0.25);
  EXPECT_FALSE(j.warnings.empty());
}

TEST(Jsurf, MalformedValuesAreLocated) {
  expect_error("surface_equation=x\nscale_factor=abc\n", "expected a number, got 'abc'", 2, 14);
  expect_error("surface_equation=x\nbackground_color=1 1\n", "expected 3 numbers, got 2", 2, 20);
  expect_error("surface_equation=x\nrotation_matrix=1 0 0\n", "expected 16 numbers", 2, 21);
  expect_error("surface_equation=x\ncamera_type=FISHEYE\n", "expected ORTHOGRAPHIC_CAMERA", 2, 13);
  expect_error("surface_equation=x\nlight_status_3=on\n", "expected ON or OFF", 2, 16);
  expect_error("surface_equation=x\nfront_material_color=1 -1 0\n", "must not be negative", 2, 24);
  expect_error("surface_equation=x\ncamera_fov_y=180\n", "between 0 and 180", 2, 14);
  expect_error("surface_equation=x\nsurface_parameter_2a=1\n", "is not a name", 2, 1);
  expect_error("scale_factor=1\n", "needs surface_equation", 0, 0);
  expect_error("a=1\nsurface_equation=\n", "surface_equation is empty", 2, 18);
}

TEST(Jsurf, EquationErrorsPointIntoTheJsurfFile) {
  // Column 18 is the equation's first character; the stray ')' is 4 further on.
  try {
    parse("# c\nsurface_equation=x^2+)\n");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.loc().file, path);
    EXPECT_EQ(e.loc().line, 2);
    EXPECT_EQ(e.loc().column, 22) << e.report();
  }
}

/// Everything jsurf fills, compared after a trip through TOML.
void expect_same(const SceneDesc& a, const SceneDesc& b) {
  expect_near(a.render.background, b.render.background, 0);
  EXPECT_EQ(a.render.shadows, b.render.shadows);
  EXPECT_EQ(a.render.shading_space, b.render.shading_space);
  EXPECT_EQ(a.camera.orthographic, b.camera.orthographic);
  expect_near(a.camera.eye, b.camera.eye, 0);
  expect_near(a.camera.target, b.camera.target, 0);
  expect_near(a.camera.up, b.camera.up, 0);
  EXPECT_EQ(a.camera.fov, b.camera.fov);
  EXPECT_EQ(a.camera.height, b.camera.height);
  ASSERT_EQ(a.lights.size(), b.lights.size());
  for (size_t i = 0; i < a.lights.size(); ++i) {
    expect_near(a.lights[i].position, b.lights[i].position, 0);
    expect_near(a.lights[i].color, b.lights[i].color, 0);
    EXPECT_EQ(a.lights[i].intensity, b.lights[i].intensity);
    EXPECT_EQ(a.lights[i].shadows, b.lights[i].shadows);
  }
  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (const auto& [name, m] : a.materials) {
    ASSERT_EQ(b.materials.count(name), 1u) << name;
    const MaterialDesc& n = b.materials.at(name);
    expect_near(m.diffuse, n.diffuse, 0);
    ASSERT_EQ(m.ambient.has_value(), n.ambient.has_value());
    if (m.ambient) expect_near(*m.ambient, *n.ambient, 0);
    expect_near(m.specular, n.specular, 0);
    EXPECT_EQ(m.shininess, n.shininess);
    EXPECT_EQ(m.model.value, n.model.value);
    ASSERT_EQ(m.back.has_value(), n.back.has_value());
    if (m.back) {
      EXPECT_EQ(m.back->value, n.back->value);
    }
  }
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (size_t i = 0; i < a.objects.size(); ++i) {
    const ObjectDesc& o = a.objects[i];
    const ObjectDesc& p = b.objects[i];
    EXPECT_EQ(o.name, p.name);
    EXPECT_EQ(o.equation.value, p.equation.value);
    ASSERT_EQ(o.params.size(), p.params.size());
    for (const auto& [k, v] : o.params) EXPECT_EQ(v.value, p.params.at(k).value) << k;
    EXPECT_EQ(o.bounds.kind, p.bounds.kind);
    EXPECT_EQ(o.bounds.radius, p.bounds.radius);
    ASSERT_EQ(o.strategy.has_value(), p.strategy.has_value());
    if (o.strategy) {
      EXPECT_EQ(o.strategy->name.value, p.strategy->name.value);
    }
    ASSERT_TRUE(p.material);
    EXPECT_EQ(o.material->value, p.material->value);
  }
}

TEST(Jsurf, ImportRoundTripsThroughToml) {
  const JsurfScene j = parse(full);
  const std::string toml = scene_to_toml(j.scene, path);
  const SceneDesc back = parse_scene_text(toml, "test.toml");
  expect_same(j.scene, back);
}

TEST(Jsurf, ImportRoundTripsQuotesAndBackslashesInTheEquation) {
  // Not a valid equation for SURFER either, but the TOML string must carry it unchanged:
  // escapes are only checked by the writer/reader pair here.
  JsurfScene j = parse("surface_equation=x^2-1\nlight_status_0=ON\n");
  j.scene.objects[0].equation.value = "x \"quoted\" \\ back\tslash";
  const SceneDesc back = parse_scene_text(scene_to_toml(j.scene, ""), "t.toml");
  EXPECT_EQ(back.objects[0].equation.value, j.scene.objects[0].equation.value);
}

// The 28 gallery files of IMAGINARY/jsurf's examples/ (Apache-2.0), committed under
// tests/scene/jsurf_gallery (its README: where they come from, the licence).
TEST(JsurfGallery, EveryRealFileImportsAndCompiles) {
  const auto gallery = testing_support::jsurf_gallery_files();
  int files = 0;
  for (const std::filesystem::path& file : gallery) {
    ++files;
    SCOPED_TRACE(file.string());
    try {
      const JsurfScene j = read_jsurf(file.string());
      // All of them are written by SURFER itself: no key is unknown.
      for (const JsurfWarning& w : j.warnings) ADD_FAILURE() << w.to_string();
      const ObjectDesc& o = j.scene.objects.at(0);
      expr::Params params;
      for (const auto& [k, v] : o.params) params[k] = v.value;
      const expr::Tape tape = expr::compile(o.equation.value, o.equation.loc, params);
      EXPECT_TRUE(tape.is_polynomial());
      EXPECT_GT(o.bounds.radius, 0);
      EXPECT_FALSE(j.scene.lights.empty());
      const SceneDesc back = parse_scene_text(scene_to_toml(j.scene, ""), "t.toml");
      expect_same(j.scene, back);
    } catch (const Error& e) {
      ADD_FAILURE() << e.report();
    }
  }
  EXPECT_EQ(files, 28);
}

}  // namespace
}  // namespace zs
