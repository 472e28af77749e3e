#include "scene/scene_file.h"

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <utility>

#include <fmt/format.h>
#include <glm/vec3.hpp>

#include "core/file.h"
#include "core/text.h"
#include "scene/material_reader.h"
#include "scene/object_reader.h"
#include "scene/toml_reader.h"
#include "scene/volume_scene.h"

// The zeroset schema on top of toml_reader. Each read_* function first reads every key it knows
// (type and range errors at the value), then rejects unknown keys, then checks the combinations
// (position XOR direction, eye != target, ...) — so a typo is reported as a typo, not as a
// missing key.

namespace zs {

namespace {

constexpr std::int64_t max_image_size = 16384;
constexpr std::int64_t max_samples = 1024;
constexpr std::int64_t max_tile_size = RenderDesc::max_tile_size;

/// An integer under `key` in [lo, hi]; `fallback` when absent.
int ranged_integer(TableReader& reader, std::string_view key, std::int64_t lo, std::int64_t hi,
                   int fallback) {
  const auto value = reader.integer(key);
  if (!value) return fallback;
  if (value->value < lo || value->value > hi) {
    fail(value->loc, fmt::format("{} must be between {} and {}, got {}", key, lo, hi, value->value));
  }
  return static_cast<int>(value->value);
}

/// An image dimension: at least one pixel, at most max_image_size.
int image_size(TableReader& reader, std::string_view key, int fallback) {
  const auto value = reader.integer(key);
  if (!value) return fallback;
  if (value->value < 1) {
    fail(value->loc, fmt::format("{} must be at least 1 pixel, got {}", key, value->value));
  }
  if (value->value > max_image_size) {
    fail(value->loc, fmt::format("absurd resolution: {} = {} is above the limit of {} pixels", key,
                                 value->value, max_image_size));
  }
  return static_cast<int>(value->value);
}

double nonnegative_number(TableReader& reader, std::string_view key, double fallback) {
  const auto value = reader.number(key);
  if (!value) return fallback;
  if (value->value < 0) {
    fail(value->loc, fmt::format("{} must not be negative, got {}", key, value->value));
  }
  if (value->value > kMaxSceneQuantity)
    fail(value->loc, fmt::format("{} = {} is above the limit of {:.0e}", key, value->value,
                                 kMaxSceneQuantity));
  return value->value;
}

std::optional<glm::dvec3> nonnegative_vec3(TableReader& reader, std::string_view key) {
  const auto value = reader.vec3(key);
  if (!value) return std::nullopt;
  return nonnegative(*value, key);
}

/// A boolean under `key`; `fallback` when absent.
bool boolean(TableReader& reader, std::string_view key, bool fallback) {
  const toml::node* node = reader.get(key);
  if (!node) return fallback;
  if (!node->is_boolean())
    fail(reader.doc().loc(*node),
         fmt::format("expected true or false for '{}', got {}", key, type_name(*node)));
  return node->as_boolean()->get();
}

RenderDesc read_render(const TomlDocument& doc, const toml::table& table) {
  TableReader reader(doc, table, "[render]");
  RenderDesc render;
  render.loc = reader.loc();
  render.width = image_size(reader, "width", render.width);
  render.height = image_size(reader, "height", render.height);
  if (std::int64_t{render.width} * render.height > kMaxImagePixels) {
    const auto height = reader.integer("height");
    fail(height ? height->loc : render.loc, pixel_limit_message(render.width, render.height));
  }
  render.samples = ranged_integer(reader, "samples", 1, max_samples, render.samples);
  if (const auto* node = reader.get("strategy")) render.strategy = read_strategy(doc, *node);
  if (auto background = nonnegative_vec3(reader, "background")) render.background = *background;
  render.tile_size = ranged_integer(reader, "tile_size", 1, max_tile_size, render.tile_size);
  render.max_depth = ranged_integer(reader, "max_depth", 0, 64, render.max_depth);
  if (auto precision = reader.string("precision")) render.precision = checked_precision(*precision);
  render.shadows = boolean(reader, "shadows", render.shadows);
  if (auto space = reader.string("shading_space")) {
    if (space->value == "linear") {
      render.shading_space = RenderDesc::ShadingSpace::linear;
    } else if (space->value == "display") {
      render.shading_space = RenderDesc::ShadingSpace::display;
    } else {
      fail(space->loc, fmt::format("unknown shading_space '{}'{}: use linear or display",
                                   space->value, did_you_mean(space->value, {"linear", "display"})));
    }
  }
  reader.reject_unknown();
  return render;
}

LightDesc read_light(const TomlDocument& doc, const toml::table& table) {
  TableReader reader(doc, table, "[[light]]");
  LightDesc light;
  light.loc = reader.loc();
  const auto position = reader.vec3("position");
  const auto direction = reader.vec3("direction");
  if (auto color = nonnegative_vec3(reader, "color")) light.color = *color;
  light.intensity = nonnegative_number(reader, "intensity", light.intensity);
  light.shadows = boolean(reader, "shadows", light.shadows);
  reader.reject_unknown();

  if (position && direction) {
    fail(reader.key_loc("direction"),
         "a light has a position (point light) or a direction (directional light), not both");
  }
  if (!position && !direction) {
    fail(light.loc, "a light needs position = [x, y, z] (point light) or direction = [x, y, z] "
                    "(directional light)");
  }
  if (position) {
    light.position = position->value;
  } else {
    if (direction->value == glm::dvec3(0)) fail(direction->loc, "light direction is zero");
    light.directional = true;
    light.direction = direction->value;
  }
  return light;
}

MaterialDesc read_material(const TomlDocument& doc, const std::string& name,
                           const toml::table& table) {
  TableReader reader(doc, table, fmt::format("[material.{}]", name));
  MaterialDesc material;
  material.name = name;
  material.loc = reader.loc();
  read_material_keys(reader, material);
  material.back = reader.string("back");
  reader.reject_unknown();
  return material;
}

std::map<std::string, MaterialDesc> read_materials(const TomlDocument& doc,
                                                   const toml::node& node) {
  const toml::table& table = read_table(doc, node, "'material'");
  std::map<std::string, MaterialDesc> materials;
  for (const auto& [key, value] : entries_in_file_order(doc, table)) {
    const std::string name(key->str());
    if (!value->is_table()) {
      fail(doc.loc(*key), fmt::format("expected a table [material.{}] for material '{}', got {} "
                                      "(materials are written [material.NAME])",
                                      name, name, type_name(*value)));
    }
    materials.emplace(name, read_material(doc, name, *value->as_table()));
  }
  for (const auto& [name, material] : materials) {
    if (material.back) check_material_ref(*material.back, materials);
  }
  return materials;
}

EnvironmentDesc read_environment(const TomlDocument& doc, const toml::table& table) {
  TableReader reader(doc, table, "[environment]");
  EnvironmentDesc env;
  env.loc = reader.loc();
  int kinds = 0;
  if (auto color = nonnegative_vec3(reader, "color")) {
    env.kind = EnvironmentDesc::Kind::color;
    env.color = *color;
    ++kinds;
  }
  if (auto latlong = reader.string("latlong")) {
    env.kind = EnvironmentDesc::Kind::latlong;
    latlong->value = scene_relative_file(*latlong, doc.path());
    env.path = *latlong;
    ++kinds;
  }
  if (auto cubemap = reader.string("cubemap")) {
    env.kind = EnvironmentDesc::Kind::cubemap;
    const size_t at = cubemap->value.find("{face}");
    if (at == std::string::npos) {
      cubemap->value = scene_relative_file(*cubemap, doc.path());  // one cross-layout image
    } else {
      // Check every face now; keep the pattern, resolved like a file name.
      for (const char* face : {"px", "nx", "py", "ny", "pz", "nz"}) {
        std::string file = cubemap->value;
        file.replace(at, 6, face);
        scene_relative_file({file, cubemap->loc}, doc.path());
      }
      namespace fs = std::filesystem;
      if (fs::path(cubemap->value).is_relative())
        cubemap->value = (fs::path(doc.path()).parent_path() / cubemap->value).string();
    }
    env.path = *cubemap;
    ++kinds;
  }
  env.intensity = nonnegative_number(reader, "intensity", env.intensity);
  if (auto rotate = reader.number("rotate")) env.rotate = rotate->value;
  env.filter = read_texture_filter(reader);
  reader.reject_unknown();
  if (kinds != 1)
    fail(env.loc, "[environment] needs exactly one of color, latlong, cubemap");
  return env;
}

/// The tables of `[[name]]`; `[name]` (a single table) is a common slip and gets its own message.
std::vector<const toml::table*> array_of_tables(const TomlDocument& doc, const toml::node& node,
                                                std::string_view name) {
  if (node.is_table()) {
    fail(doc.loc(node), fmt::format("'{}' must be an array of tables: write [[{}]], not [{}]",
                                    name, name, name));
  }
  const auto* array = node.as_array();
  if (array == nullptr) {
    fail(doc.loc(node), fmt::format("expected an array of tables [[{}]] for '{}', got {}", name,
                                    name, type_name(node)));
  }
  std::vector<const toml::table*> tables;
  for (const toml::node& element : *array) {
    tables.push_back(&read_table(doc, element, fmt::format("each '{}'", name)));
  }
  return tables;
}

SceneDesc parse_scene(std::string_view text, const std::string& path) {
  const TomlDocument doc(text, path);
  TableReader top(doc, doc.root(), "the scene file");
  const toml::node* render = top.get("render");
  const toml::node* environment = top.get("environment");
  const toml::node* camera = top.get("camera");
  const toml::node* light = top.get("light");
  const toml::node* material = top.get("material");
  const toml::node* object = top.get("object");
  const toml::node* volume = top.get("volume");
  if (const auto unknown = top.unknown_keys(); !unknown.empty()) {
    const toml::key& key = *unknown.front();
    const std::string name(key.str());
    const toml::node& value = *doc.root().get(name);
    const bool is_table = value.is_table() || value.is_array_of_tables();
    fail(doc.loc(key), fmt::format("unknown {} '{}'{}", is_table ? "table" : "top-level key", name,
                                   did_you_mean(name, top.known_keys())));
  }

  SceneDesc scene;
  scene.path = path;
  if (render != nullptr) scene.render = read_render(doc, read_table(doc, *render, "'render'"));
  if (camera != nullptr) scene.camera = read_camera(doc, read_table(doc, *camera, "'camera'"));
  if (environment != nullptr)
    scene.environment = read_environment(doc, read_table(doc, *environment, "'environment'"));
  if (light != nullptr) {
    for (const toml::table* table : array_of_tables(doc, *light, "light")) {
      scene.lights.push_back(read_light(doc, *table));
    }
  }
  // Materials before objects, wherever they are written, so object references can be checked.
  if (material != nullptr) scene.materials = read_materials(doc, *material);
  if (object != nullptr) {
    const auto tables = array_of_tables(doc, *object, "object");
    for (size_t i = 0; i < tables.size(); ++i) {
      scene.objects.push_back(read_object(doc, *tables[i], i, scene.materials));
    }
  }
  if (volume != nullptr) {
    const auto tables = array_of_tables(doc, *volume, "volume");
    for (size_t i = 0; i < tables.size(); ++i) scene.volumes.push_back(read_volume(doc, *tables[i], i));
  }
  // No [camera]: the first catalog surface that recommends a view frames the scene.
  if (camera == nullptr) {
    for (const ObjectDesc& o : scene.objects) {
      if (!o.surface_camera) continue;
      scene.camera = *o.surface_camera;
      break;
    }
  }
  return scene;
}

}  // namespace

std::string pixel_limit_message(int width, int height) {
  return fmt::format("image of {} x {} pixels ({:.0f} million) is above the limit of {} pixels "
                     "(8192 x 8192; the film keeps 40 bytes a pixel)",
                     width, height, static_cast<double>(width) * height / 1e6, kMaxImagePixels);
}

SceneDesc parse_scene_text(std::string_view text, const std::string& path) {
  try {
    return parse_scene(text, path);
  } catch (Error& error) {
    // Show the offending line with a caret; columns are code points, as toml++ counts them.
    if (error.excerpt().empty() && error.loc().file == path && error.loc().line > 0) {
      std::string line = source_line(text, error.loc().line);
      if (!line.empty()) error.with_excerpt(std::move(line), error.loc().column);
    }
    throw;
  }
}

SceneDesc read_scene_file(const std::string& path) {
  return parse_scene_text(read_file(path, kMaxTextFileBytes, "the scene file"), path);
}

}  // namespace zs
