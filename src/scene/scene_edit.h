// scene/scene_edit: a scene file's text with a view's changes laid over it — camera, image size,
// samples, shadows, strategy and parameter values — for `zeroset view`'s "save scene". The rest
// of the file stays as written (toml++ reformats it and drops comments).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "scene/scene_desc.h"

namespace zs {

/// What a view changed; an unset field leaves the file's own value.
struct SceneEdit {
  std::optional<CameraDesc> camera;  ///< eye, target, up and fov (or height) are written
  std::optional<int> width, height, samples;
  std::optional<bool> shadows;
  /// Every object's strategy, as SceneOverrides::strategy: an object's own strategy of another
  /// name is replaced by this name (one of the same name keeps its options).
  std::optional<std::string> strategy;
  /// Parameter values per object index (the file's [[object]] order): `params.NAME = value`.
  std::map<size_t, std::map<std::string, double>> params;
};

/// `text` (a scene that parse_scene_text accepts) with `edit` applied, as TOML. Floating-point
/// values are written with max_digits10 digits, so they read back to the same doubles.
std::string edit_scene_text(std::string_view text, const std::string& path, const SceneEdit& edit);

}  // namespace zs
