// scene/scene_file: reads a TOML scene file (docs/scene-format.md) into a checked SceneDesc.
// Every value is checked for type and range and keeps its file:line:col; unknown keys are errors
// with a hint.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "scene/scene_desc.h"

namespace zs {

/// The most pixels an image may have (width × height; each side is at most 16384).
inline constexpr std::int64_t kMaxImagePixels = std::int64_t{1} << 26;

/// The error for an image above kMaxImagePixels.
std::string pixel_limit_message(int width, int height);

/// Reads and checks a scene file; throws zs::Error (input) with file:line:col on any problem.
SceneDesc read_scene_file(const std::string& path);

/// Same for text already in memory; `path` is used in messages.
SceneDesc parse_scene_text(std::string_view text, const std::string& path);

}  // namespace zs
