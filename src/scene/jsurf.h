// scene/jsurf: reads IMAGINARY SURFER's .jsurf files (Java properties) into a SceneDesc, and writes
// a SceneDesc back out as a zeroset TOML scene (`zeroset import`); the properties reader is
// scene/jsurf_reader.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "scene/jsurf_reader.h"
#include "scene/scene_desc.h"

namespace zs {

/// A scene read from a .jsurf file and what the reader had to say about it.
struct JsurfScene {
  SceneDesc scene;
  std::vector<JsurfWarning> warnings;
};

/// Reads a .jsurf file; throws zs::Error (input) with file:line:col on a malformed line or value.
JsurfScene read_jsurf(const std::string& path);

/// Same for text already in memory; `path` names it in messages and gives the object its name.
JsurfScene parse_jsurf_text(std::string_view text, const std::string& path);

/// The scene as a zeroset TOML scene file that parse_scene_text reads back to the same values.
/// Covers what read_jsurf produces: [render] background, shadows and shading_space, [camera],
/// [[light]]s, materials with their shading model and a back material, and implicit objects
/// with params, sphere or box bounds and a strategy name.
/// `source` (may be empty) is named in the header comment.
std::string scene_to_toml(const SceneDesc& scene, const std::string& source);

}  // namespace zs
