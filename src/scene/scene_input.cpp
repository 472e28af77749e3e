#include "scene/scene_input.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "core/text.h"
#include "scene/jsurf.h"
#include "scene/scene_file.h"

namespace zs {

bool is_jsurf_path(const std::string& path) {
  return lowercase(std::filesystem::path(path).extension().string()) == ".jsurf";
}

SceneDesc read_any_scene_file(const std::string& path, std::vector<std::string>& warnings) {
  if (!is_jsurf_path(path)) return read_scene_file(path);
  JsurfScene jsurf = read_jsurf(path);
  for (const JsurfWarning& w : jsurf.warnings) warnings.push_back(w.to_string());
  return std::move(jsurf.scene);
}

SceneDesc read_any_scene_file(const std::string& path) {
  std::vector<std::string> warnings;
  SceneDesc scene = read_any_scene_file(path, warnings);
  for (const std::string& w : warnings) fmt::print(stderr, "{}\n", w);
  return scene;
}

}  // namespace zs
