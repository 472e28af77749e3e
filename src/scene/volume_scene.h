// scene/volume_scene: the [[volume]] table of a scene file — read with every value located —
// and its volumes built for the renderer (expressions compiled, grid files read).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "geom/volume.h"
#include "scene/scene_desc.h"
#include "scene/toml_reader.h"

namespace zs {

/// One [[volume]] (`index` 0-based, for the default name "volume N").
VolumeDesc read_volume(const TomlDocument& doc, const toml::table& table, size_t index);

/// The volumes of a scene; a grid file used twice is read once. Bad grid files and equations
/// throw zs::Error at their place; notes such as a grid stretched out of its voxel proportions
/// go to `warnings`.
std::vector<Volume> build_volumes(const std::vector<VolumeDesc>& volumes,
                                  std::vector<std::string>& warnings);

/// The marching step a volume gets when the file gives none: the diagonal of its bounds' box
/// (a sphere's enclosing cube) carried into the world by the transform, / 256.
double default_volume_step(const BoundsDesc& bounds, const glm::dmat4& world_from_object);

}  // namespace zs
