// scene/scene_edit: a view's changes written into a scene file's TOML (toml++ in, toml++ out).
#include "scene/scene_edit.h"

#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/error.h"

namespace zs {
namespace {

toml::array vec3(const glm::dvec3& v) { return toml::array{v.x, v.y, v.z}; }

toml::table& table_at(toml::table& root, std::string_view key) {
  if (toml::table* t = root[key].as_table()) return *t;
  root.insert_or_assign(key, toml::table{});
  return *root[key].as_table();
}

/// The name a `strategy` value gives: a string, or a table's `name`.
std::string strategy_name(const toml::node& node) {
  if (const auto* s = node.as_string()) return s->get();
  if (const auto* t = node.as_table())
    if (const auto* n = (*t)["name"].as_string()) return n->get();
  return {};
}

void set_strategy(toml::table& table, const std::string& name, bool always) {
  const toml::node* node = table.get("strategy");
  if (node ? strategy_name(*node) != name : always) table.insert_or_assign("strategy", name);
}

}  // namespace

std::string edit_scene_text(std::string_view text, const std::string& path, const SceneEdit& edit) {
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    // The caller hands text the scene reader accepted; a failure here is a bug, not input.
    throw Error(SourceLoc{path, static_cast<int>(e.source().begin.line),
                          static_cast<int>(e.source().begin.column)},
                fmt::format("internal error: the scene does not parse again: {}", e.description()),
                ErrorKind::runtime);
  }
  if (edit.width || edit.height || edit.samples || edit.shadows || edit.strategy) {
    toml::table& render = table_at(root, "render");
    if (edit.width) render.insert_or_assign("width", *edit.width);
    if (edit.height) render.insert_or_assign("height", *edit.height);
    if (edit.samples) render.insert_or_assign("samples", *edit.samples);
    if (edit.shadows) render.insert_or_assign("shadows", *edit.shadows);
    if (edit.strategy) set_strategy(render, *edit.strategy, true);
  }
  if (edit.camera) {
    toml::table& camera = table_at(root, "camera");
    camera.insert_or_assign("eye", vec3(edit.camera->eye));
    camera.insert_or_assign("target", vec3(edit.camera->target));
    camera.insert_or_assign("up", vec3(edit.camera->up));
    if (edit.camera->orthographic) {
      camera.insert_or_assign("projection", "orthographic");
      camera.insert_or_assign("height", edit.camera->height);
    } else {
      camera.insert_or_assign("fov", edit.camera->fov);
    }
  }
  toml::array* objects = root["object"].as_array();
  if (objects) {
    for (size_t i = 0; i < objects->size(); ++i) {
      toml::table* object = (*objects)[i].as_table();
      if (!object) continue;
      if (edit.strategy && !object->contains("mesh")) set_strategy(*object, *edit.strategy, false);
      const auto changed = edit.params.find(i);
      if (changed == edit.params.end()) continue;
      if (!object->contains("params")) {
        toml::table inline_params;
        inline_params.is_inline(true);  // `params = { … }`, as scene files write it
        object->insert_or_assign("params", std::move(inline_params));
      }
      toml::table& params = *(*object)["params"].as_table();
      for (const auto& [name, value] : changed->second) params.insert_or_assign(name, value);
    }
  }
  std::ostringstream out;
  out << toml::toml_formatter(root) << '\n';
  return out.str();
}

}  // namespace zs
