// scene/jsurf: the SURFER semantics of a .jsurf file's keys (scene/jsurf_reader reads them) turned
// into a SceneDesc, and a SceneDesc written back out as a zeroset TOML scene.
#include "scene/jsurf.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <set>
#include <utility>

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "core/file.h"
#include "core/text.h"
#include "expr/expr.h"
#include "roots/restrict.h"
#include "scene/shading_model.h"
#include "scene/toml_reader.h"

// What the keys mean is what SURFER (IMAGINARY/SURFER, Apache-2.0) does with them when it opens a
// file, read from its sources and jsurf's (IMAGINARY/jsurf, the renderer SURFER runs):
// - SURFER control/RenderArea.java `load`: surface_equation, surface_parameter_<name>, camera_*
//   (Camera.loadProperties), front_/back_material_* (Material.loadProperties), light_*_0..7 (all
//   lights OFF unless the file turns them on), background_color, scale_factor and
//   rotation_matrix. Nothing else: transform_matrix and surface_transform_matrix, which
//   RenderArea.store writes (FileFormat.save) beside `transform` and `surface_transform`, are not
//   read back, and the camera's transform is replaced before every frame
//   (`setOptimalCameraDistance`: lookAt from (0, 0, d) toward −z, up +y, with d = 1 for the
//   orthographic camera and 1/sin(fov/2) for the perspective one, so that the clip sphere just
//   fills the view). The view transform is the rotation, the surface transform 10^scale_factor.
// - jsurf util/BasicIO.java: colours and points are three numbers, matrices sixteen, row by row
//   (m00 m01 m02 m03 m10 …), read with a US-locale Scanner.
// - rendering/Camera.java: camera_type ORTHOGRAPHIC_CAMERA | PERSPECTIVE_CAMERA, camera_fov_y
//   (vertical, degrees), camera_height (orthographic view height); defaults orthographic, 60°, 2.
//   The camera looks down −z with +y up in camera space.
// - rendering/cpu/RayCreator.java: camera space → clipping space is rotation · camera⁻¹, and
//   clipping space → surface space is the surface transform; rendering/cpu/clipping/
//   ClipToSphere.java clips to the unit sphere of clipping space — radius 10^scale_factor in
//   surface (equation) coordinates.
// - rendering/cpu/PixelRenderStrategy.java `shade` ("calculates the shading in camera space"):
//   light positions are camera-space points; front material where n·v > 0, else back.
// - rendering/cpu/Shader.java, LightProducts.java, Material.java: per light with n·l > 0,
//   colour · diffuse_intensity · light colour · intensity · (n·l) plus white · specular_intensity
//   · light colour · intensity · (n·h)^shininess (Blinn–Phong, h = normalize(l + v)), on top of
//   colour · ambient_intensity; no shadow test; the sum clamped to 1 and written as the 8-bit
//   display value (java.awt.Color). Material defaults 0.5 grey, 0.1, 0.23232, 0.9, shininess 1.
//   CPUAlgebraicSurfaceRenderer.java scales the back ambient colour by the front's intensity.
//   (A key a file omits keeps, in SURFER, the value of the file opened before — session state a
//   file reader cannot know; the defaults above are jsurf's. The gallery files omit none.)
// - rendering/LightSource.java: status ON | OFF, position, color, intensity (default 1).
// So a SURFER scene is shaded in display values ([render] shading_space = "display"), with the
// blinn-phong model, and without shadows; the colours are taken as they are written.
// The equation language (parser/AlgebraicExpression.g): + - * / ^, numbers, identifiers, calls;
// no implicit multiplication. Every identifier other than x, y, z is a parameter
// (AlgebraicExpressionWalker.g `createVariable`) — so `pi` or `e` there are parameters, not
// constants. zeroset's grammar accepts every SURFER expression with the same precedence
// (unary minus below ^, ^ right-associative), so the only translation needed is renaming
// parameters whose names zeroset reserves.

namespace zs {

namespace {

/// A SURFER material: Material.java's fields and defaults.
struct SurferMaterial {
  glm::dvec3 color{0.5, 0.5, 0.5};
  double ambient = 0.1, diffuse = 0.23232, specular = 0.9, shininess = 1.0;
};

SurferMaterial read_surfer_material(JsurfReader& reader, const std::string& prefix) {
  SurferMaterial m;
  if (auto c = reader.color(prefix + "color")) m.color = *c;
  auto intensity = [&](const std::string& key, double& out) {
    if (auto v = reader.number(prefix + key)) {
      if (*v < 0) fail(reader.get(prefix + key)->value_loc, fmt::format("{}{} must not be negative, got {}", prefix, key, *v));
      out = *v;
    }
  };
  intensity("ambient_intensity", m.ambient);
  intensity("diffuse_intensity", m.diffuse);
  // SURFER's own gallery files spell it `specular_iIntensity` (23 of the 28), a key no
  // Material.loadProperties reads: SURFER keeps the material's previous value, and since it
  // opens gallery/default.jsurf at start (specular_intensity 0.5, front and back) and the
  // gallery files all say 0.5 either way, SURFER shows them with the value the misspelt key
  // gives. So both spellings are taken; the correct one wins when a file has both.
  const Property* misspelt = reader.get(prefix + "specular_iIntensity");
  const Property* correct = reader.get(prefix + "specular_intensity");
  if (misspelt && correct) {
    reader.warn(misspelt->key_loc, fmt::format("both {0}specular_intensity and "
                                               "{0}specular_iIntensity are given; using "
                                               "{0}specular_intensity",
                                               prefix));
  }
  intensity(correct ? "specular_intensity" : "specular_iIntensity", m.specular);
  intensity("shininess", m.shininess);
  return m;
}

/// A SURFER material in zeroset's terms: display values, Blinn–Phong (Shader.java).
MaterialDesc to_material(const std::string& name, const SurferMaterial& m, double ambient) {
  MaterialDesc d;
  d.name = name;
  d.model = {std::string(blinn_phong_model().name), {}};
  d.diffuse = m.color * m.diffuse;
  d.ambient = m.color * ambient;
  d.specular = glm::dvec3(m.specular);
  d.shininess = m.shininess;
  return d;
}

std::string stem_of(const std::string& path) {
  std::string stem = std::filesystem::path(path).stem().string();
  return stem.empty() ? std::string("surface") : stem;
}

bool is_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

/// Walks an equation token by token: `on_name(name, is_call)` for each identifier (a call when
/// '(' follows), `on_other(text)` for each number (exponent included, so that the `e` of 1e5 is
/// not taken for a name) and every other character.
template <class OnName, class OnOther>
void scan_equation(const std::string& text, OnName on_name, OnOther on_other) {
  auto is_digit = [&](size_t k) {
    return k < text.size() && std::isdigit(static_cast<unsigned char>(text[k]));
  };
  size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    size_t j = i + 1;
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_')) ++j;
      size_t k = j;
      while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
      on_name(text.substr(i, j - i), k < text.size() && text[k] == '(');
    } else if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      while (is_digit(j) || (j < text.size() && text[j] == '.')) ++j;
      if (j < text.size() && (text[j] == 'e' || text[j] == 'E')) {
        size_t k = j + 1;
        if (k < text.size() && (text[k] == '+' || text[k] == '-')) ++k;
        if (is_digit(k)) {
          j = k;
          while (is_digit(j)) ++j;
        }
      }
      on_other(text.substr(i, j - i));
    } else {
      on_other(text.substr(i, 1));
    }
    i = j;
  }
}

/// The equation with each whole-word identifier `from` (not followed by '(') replaced by `to`.
std::string rename_identifier(const std::string& text, const std::string& from,
                              const std::string& to) {
  std::string out;
  scan_equation(
      text, [&](const std::string& name, bool call) { out += (name == from && !call) ? to : name; },
      [&](const std::string& other) { out += other; });
  return out;
}

/// The identifiers of `text` used as values (not called), numbers' exponents skipped.
std::set<std::string> value_identifiers(const std::string& text) {
  std::set<std::string> names;
  scan_equation(
      text, [&](const std::string& name, bool call) { if (!call) names.insert(name); },
      [](const std::string&) {});
  return names;
}

/// SURFER's camera distance from the clip sphere's centre, in clipping-space units
/// (RenderArea.setOptimalCameraDistance, which computes it in float): 1 for the orthographic
/// camera, 1/sin(fov/2) for the perspective one, whose view the unit sphere then just fills.
double surfer_camera_distance(bool orthographic, double fov_degrees) {
  if (orthographic) return 1.0;
  return static_cast<float>(1.0 / std::sin(M_PI / 180.0 * (fov_degrees / 2.0)));
}

/// True when the 3×3 part of `m` is a rotation (or reflection) times a uniform scale, to a
/// relative 1e-4 — the gallery files' matrices are printed as floats (7 digits).
bool is_similarity(const glm::dmat4& m) {
  const glm::dmat3 a(m);
  const glm::dmat3 g = glm::transpose(a) * a;
  const double k = (g[0][0] + g[1][1] + g[2][2]) / 3;
  if (!(k > 0)) return false;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r)
      if (std::abs(g[c][r] - (c == r ? k : 0.0)) > 1e-4 * k) return false;
  return true;
}

const std::vector<std::string>& known_keys() {
  static const std::vector<std::string> keys = [] {
    // Every key SURFER writes (RenderArea.store), whether or not its loader reads it.
    std::vector<std::string> k = {"surface_equation", "camera_type", "camera_fov_y",
                                  "camera_height", "camera_transform", "rotation_matrix",
                                  "transform_matrix", "surface_transform_matrix", "transform",
                                  "surface_transform", "scale_factor", "background_color"};
    for (const char* side : {"front_material_", "back_material_"})
      for (const char* f : {"color", "ambient_intensity", "diffuse_intensity",
                            "specular_intensity", "specular_iIntensity", "shininess"})
        k.push_back(std::string(side) + f);
    for (int i = 0; i < 8; ++i)
      for (const char* f : {"status", "position", "color", "intensity"})
        k.push_back(fmt::format("light_{}_{}", f, i));
    k.push_back("surface_parameter_a");
    return k;
  }();
  return keys;
}

/// expr::compile of a .jsurf equation, its errors located in the file.
expr::Tape compile_located(const std::string& equation, const Property& property,
                           const expr::Params& params) {
  try {
    return expr::compile(equation, property.value_loc, params);
  } catch (const Error& e) {
    // The parser counts columns along the value as one line from its start; continuations and
    // escapes moved its characters apart in the file: map the column back through them.
    if (e.loc().file != property.value_loc.file || e.loc().line != property.value_loc.line ||
        e.loc().column < property.value_loc.column || property.value_char_locs.empty())
      throw;
    size_t code_points = static_cast<size_t>(e.loc().column - property.value_loc.column);
    size_t byte = 0;
    for (; byte < equation.size(); ++byte) {
      if ((static_cast<unsigned char>(equation[byte]) & 0xC0) == 0x80) continue;
      if (code_points-- == 0) break;
    }
    const SourceLoc& at = byte < property.value_char_locs.size() ? property.value_char_locs[byte]
                                                                 : property.value_char_locs.back();
    // No excerpt: parse_jsurf_text shows the file's own line under the message.
    throw Error(at, e.message(), e.kind());
  }
}

JsurfScene parse_jsurf(std::string_view text, const std::string& path) {
  JsurfScene result;
  const std::vector<Property> properties = parse_properties(text, path);
  JsurfReader reader(properties, result.warnings);
  SceneDesc& scene = result.scene;
  scene.path = path;
  const SourceLoc file_loc{path, 0, 0};

  // --- the surface
  const Property* equation = reader.get("surface_equation");
  if (!equation) fail(file_loc, "a .jsurf file needs surface_equation = <polynomial in x, y, z>");
  ObjectDesc object;
  object.name = stem_of(path);
  object.loc = equation->key_loc;
  object.equation = {equation->value, equation->value_loc};
  if (object.equation.value.find_first_not_of(" \t\f\r\n") == std::string::npos)
    fail(equation->value_loc, "surface_equation is empty");

  const std::string prefix = "surface_parameter_";
  std::vector<const Property*> parameters;
  for (const auto& [key, p] : reader.all())
    if (key.rfind(prefix, 0) == 0) parameters.push_back(&p);
  for (const Property* p : parameters) {
    const std::string name = p->key.substr(prefix.size());
    if (!is_identifier(name))
      fail(p->key_loc, fmt::format("parameter name '{}' is not a name (letters, digits, _)", name));
    const auto value = reader.number(p->key);
    std::string used = name;
    if (expr::is_reserved_name(name)) {
      // SURFER takes every name but x, y, z as a parameter; zeroset reserves its constants and
      // function names, so such a parameter gets a fresh name in the equation.
      used = name + "_";
      while (expr::is_reserved_name(used) || reader.all().count(prefix + used) != 0) used += "_";
      object.equation.value = rename_identifier(object.equation.value, name, used);
      reader.warn(p->key_loc, fmt::format("parameter '{}' is renamed '{}': '{}' is reserved in "
                                          "zeroset's equation language",
                                          name, used, name));
    }
    object.params[used] = {*value, p->value_loc};
  }
  // A name SURFER would read as a (missing) parameter but zeroset as a constant.
  for (const std::string& name : value_identifiers(object.equation.value)) {
    if (expr::is_reserved_name(name) && name != "x" && name != "y" && name != "z" &&
        object.params.count(name) == 0) {
      reader.warn(equation->value_loc,
                  fmt::format("'{}' in the equation is a constant in zeroset but a parameter "
                              "(with no surface_parameter_{} value) in SURFER",
                              name, name));
    }
  }

  // --- clipping: a sphere of radius 10^scale_factor in surface coordinates
  double scale = 1;
  if (auto s = reader.number("scale_factor")) {
    scale = std::pow(10.0, *s);
    if (!(scale > 0) || !std::isfinite(scale))
      fail(reader.get("scale_factor")->value_loc,
           fmt::format("scale_factor {} gives no usable clip radius 10^{}", *s, *s));
  }
  // Read (so that a malformed one is reported) but, as in SURFER, not used.
  for (const char* ignored : {"surface_transform_matrix", "transform_matrix", "camera_transform",
                              "transform", "surface_transform"})
    reader.matrix(ignored);
  object.bounds.kind = BoundsDesc::Kind::sphere;
  object.bounds.radius = scale;
  if (const Property* s = reader.get("scale_factor")) object.bounds.loc = s->value_loc;

  // Check the equation now, so that its errors point into the .jsurf file; SURFER's
  // default root finder (DescartesRootFinder, CPUAlgebraicSurfaceRenderer.java) when zeroset's
  // descartes strategy can take the polynomial.
  expr::Params params;
  for (const auto& [name, value] : object.params) params[name] = value.value;
  const expr::Tape tape = compile_located(object.equation.value, *equation, params);
  if (tape.is_polynomial() && tape.degree() >= 1 && tape.degree() <= RayPolynomial::max_degree)
    object.strategy = StrategyDesc{{"descartes", equation->key_loc}, {}, {}};

  // --- camera: world = surface space; world_from_camera = scale · rotation · camera⁻¹, the
  // camera placed by SURFER's setOptimalCameraDistance (see the top of this file).
  CameraDesc& camera = scene.camera;
  camera.loc = file_loc;
  if (auto type = reader.word("camera_type", {"ORTHOGRAPHIC_CAMERA", "PERSPECTIVE_CAMERA"}))
    camera.orthographic = *type == "ORTHOGRAPHIC_CAMERA";
  else
    camera.orthographic = true;  // Camera.java's default
  camera.fov = 60;
  if (auto fov = reader.number("camera_fov_y")) {
    if (!(*fov > 0 && *fov < 180))
      fail(reader.get("camera_fov_y")->value_loc,
           fmt::format("camera_fov_y must be between 0 and 180 degrees, got {}", *fov));
    camera.fov = *fov;
  }
  double height = 2;
  if (auto h = reader.number("camera_height")) {
    if (!(*h > 0))
      fail(reader.get("camera_height")->value_loc,
           fmt::format("camera_height must be positive, got {}", *h));
    height = *h;
  }
  const glm::dmat4 rotation = reader.matrix("rotation_matrix").value_or(glm::dmat4(1.0));
  if (glm::determinant(glm::dmat3(rotation)) == 0)
    fail(reader.get("rotation_matrix")->value_loc, "the rotation_matrix is singular");
  const glm::dmat4 world_from_camera =
      glm::dmat4(glm::dmat3(scale)) * rotation *
      glm::translate(glm::dmat4(1.0), {0, 0, surfer_camera_distance(camera.orthographic, camera.fov)});
  if (!is_similarity(world_from_camera)) {
    const Property* p = reader.get("rotation_matrix");
    reader.warn(p ? p->key_loc : file_loc,
                "the view transform is not a rotation and uniform scale; zeroset's camera keeps "
                "only its view direction, up vector and scale");
  }
  const glm::dvec3 eye(world_from_camera * glm::dvec4(0, 0, 0, 1));
  const glm::dvec3 forward = glm::normalize(glm::dvec3(world_from_camera * glm::dvec4(0, 0, -1, 0)));
  const glm::dvec3 up_world(world_from_camera * glm::dvec4(0, 1, 0, 0));
  camera.up = glm::normalize(up_world);
  camera.height = height * glm::length(up_world);
  // The target: the point of the view line nearest the clip sphere's centre (the origin).
  const double along = glm::dot(-eye, forward);
  camera.eye = eye;
  if (camera.orthographic && along >= scale) {
    // The eye plane misses the clip sphere (SURFER's gallery cameras touch it), so moving the
    // eye back along the view line changes nothing in the image and keeps rays well clear.
    camera.eye = eye + forward * (along - 2 * scale);
  }
  camera.target = camera.eye + forward * std::max(glm::dot(-camera.eye, forward), scale);

  // --- materials: "front", with "back" as its back material
  const SurferMaterial front = read_surfer_material(reader, "front_material_");
  const SurferMaterial back = read_surfer_material(reader, "back_material_");
  MaterialDesc front_desc = to_material("front", front, front.ambient);
  // CPUAlgebraicSurfaceRenderer.java scales the back ambient colour by the *front* material's
  // ambient intensity; kept, so that the back looks as in SURFER.
  MaterialDesc back_desc = to_material("back", back, front.ambient);
  front_desc.back = Located<std::string>{"back", {}};
  scene.materials.emplace("front", front_desc);
  scene.materials.emplace("back", back_desc);
  object.material = Located<std::string>{"front", {}};

  // --- lights: RenderArea.load turns all eight off, then reads each; positions in camera space
  for (int i = 0; i < 8; ++i) {
    const std::string n = std::to_string(i);
    const auto status = reader.word("light_status_" + n, {"ON", "OFF"});
    const auto position = reader.vec3("light_position_" + n);
    const auto color = reader.color("light_color_" + n);
    const auto intensity = reader.number("light_intensity_" + n);
    if (intensity && *intensity < 0)
      fail(reader.get("light_intensity_" + n)->value_loc,
           fmt::format("light_intensity_{} must not be negative, got {}", i, *intensity));
    if (status.value_or("OFF") != "ON") continue;
    LightDesc light;
    light.loc = reader.get("light_status_" + n)->key_loc;
    light.position = glm::dvec3(world_from_camera * glm::dvec4(position.value_or(glm::dvec3(0)), 1));
    light.color = color.value_or(glm::dvec3(1));
    light.intensity = intensity.value_or(1.0);
    scene.lights.push_back(light);
  }
  if (scene.lights.empty()) {
    // zeroset supplies two default lights to a scene without any; SURFER shows ambient only.
    reader.warn(file_loc, "no light is ON: the scene gets one light of intensity 0");
    LightDesc dark;
    dark.position = camera.eye;
    dark.intensity = 0;
    scene.lights.push_back(dark);
  }

  // --- background (RenderArea.load requires it; white when absent)
  scene.render.background = reader.color("background_color").value_or(glm::dvec3(1));
  // --- how SURFER shades (the top of this file)
  scene.render.shading_space = RenderDesc::ShadingSpace::display;
  scene.render.shadows = false;

  scene.objects.push_back(std::move(object));
  reader.warn_unknown(known_keys(), properties);
  return result;
}

// ---------------------------------------------------------------------------------------------
// TOML out

/// A double that TOML reads back as the same float: shortest round-trip digits, and always a
/// '.' or an exponent so that it is a float.
std::string toml_number(double v) {
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string toml_vec3(const glm::dvec3& v) {
  return fmt::format("[{}, {}, {}]", toml_number(v.x), toml_number(v.y), toml_number(v.z));
}

std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      case '\f': out += "\\f"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F)
          out += fmt::format("\\u{:04X}", static_cast<unsigned>(static_cast<unsigned char>(c)));
        else
          out += c;
    }
  }
  return out + "\"";
}

/// A TOML key: bare when it can be, else quoted.
std::string toml_key(const std::string& k) {
  const bool bare = !k.empty() && std::all_of(k.begin(), k.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  return bare ? k : toml_string(k);
}

}  // namespace


JsurfScene parse_jsurf_text(std::string_view text, const std::string& path) {
  try {
    return parse_jsurf(text, path);
  } catch (Error& error) {
    if (error.excerpt().empty() && error.loc().file == path && error.loc().line > 0) {
      std::string line = source_line(text, error.loc().line);
      if (!line.empty()) error.with_excerpt(std::move(line), error.loc().column);
    }
    throw;
  }
}

JsurfScene read_jsurf(const std::string& path) {
  return parse_jsurf_text(read_file(path, kMaxTextFileBytes, "the .jsurf file"), path);
}

std::string scene_to_toml(const SceneDesc& scene, const std::string& source) {
  std::string out;
  if (!source.empty())
    out += fmt::format("# Imported from {} by `zeroset import`.\n\n", source);
  const RenderDesc defaults;
  out += "[render]\n";
  out += fmt::format("width = {}\nheight = {}\nsamples = {}\n", scene.render.width,
                     scene.render.height, scene.render.samples);
  out += fmt::format("background = {}\n", toml_vec3(scene.render.background));
  if (scene.render.strategy.name.value != defaults.strategy.name.value)
    out += fmt::format("strategy = {}\n", toml_string(scene.render.strategy.name.value));
  if (scene.render.shading_space == RenderDesc::ShadingSpace::display)
    out += "# As SURFER shades (docs/scene-format.md): colours added as display values, no "
           "shadows.\nshading_space = \"display\"\n";
  if (!scene.render.shadows) out += "shadows = false\n";

  const CameraDesc& c = scene.camera;
  out += "\n[camera]\n";
  out += fmt::format("eye = {}\ntarget = {}\nup = {}\n", toml_vec3(c.eye), toml_vec3(c.target),
                     toml_vec3(c.up));
  out += fmt::format("projection = \"{}\"\n", c.orthographic ? "orthographic" : "perspective");
  out += fmt::format("fov = {}\nheight = {}\n", toml_number(c.fov), toml_number(c.height));

  for (const LightDesc& l : scene.lights) {
    out += "\n[[light]]\n";
    if (l.directional)
      out += fmt::format("direction = {}\n", toml_vec3(l.direction));
    else
      out += fmt::format("position = {}\n", toml_vec3(l.position));
    out += fmt::format("color = {}\nintensity = {}\n", toml_vec3(l.color), toml_number(l.intensity));
    if (!l.shadows) out += "shadows = false\n";
  }

  for (const auto& [name, m] : scene.materials) {
    out += fmt::format("\n[material.{}]\n", toml_key(name));
    if (m.model.value != MaterialDesc{}.model.value)
      out += fmt::format("model = {}\n", toml_string(m.model.value));
    out += fmt::format("diffuse = {}\n", toml_vec3(m.diffuse));
    if (m.ambient) out += fmt::format("ambient = {}\n", toml_vec3(*m.ambient));
    out += fmt::format("specular = {}\nshininess = {}\n", toml_vec3(m.specular),
                       toml_number(m.shininess));
    if (m.reflect != glm::dvec3(0)) out += fmt::format("reflect = {}\n", toml_vec3(m.reflect));
    if (m.back) out += fmt::format("back = {}\n", toml_string(m.back->value));
  }

  for (const ObjectDesc& o : scene.objects) {
    out += "\n[[object]]\n";
    out += fmt::format("name = {}\n", toml_string(o.name));
    out += fmt::format("equation = {}\n", toml_string(o.equation.value));
    if (!o.params.empty()) {
      std::string list;
      for (const auto& [name, value] : o.params)
        list += fmt::format("{}{} = {}", list.empty() ? "" : ", ", toml_key(name),
                            toml_number(value.value));
      out += fmt::format("params = {{ {} }}\n", list);
    }
    if (o.bounds.kind == BoundsDesc::Kind::sphere)
      out += fmt::format("bounds = {{ sphere = {} }}\n", toml_number(o.bounds.radius));
    else if (o.bounds.kind == BoundsDesc::Kind::box)
      out += fmt::format("bounds = {{ box = [{}, {}] }}\n", toml_vec3(o.bounds.lo),
                         toml_vec3(o.bounds.hi));
    if (o.strategy) out += fmt::format("strategy = {}\n", toml_string(o.strategy->name.value));
    if (o.material) out += fmt::format("material = {}\n", toml_string(o.material->value));
  }
  return out;
}

}  // namespace zs
