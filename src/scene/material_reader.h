// scene/material_reader: the keys of a material, read alike from a scene's [material.NAME] and a
// catalogue entry's [material] — colours, the shading model, mirror reflectance, a texture.
#pragma once

#include "scene/scene_desc.h"
#include "scene/toml_reader.h"

namespace zs {

/// Reads diffuse (a colour or a texture table), ambient, specular, shininess, model and reflect
/// from `reader` into `material`, each checked and located. `back` (a material's name in a scene,
/// a colour in the catalogue) and the unknown keys are the caller's.
void read_material_keys(TableReader& reader, MaterialDesc& material);

/// `filter = "bilinear" | "bicubic" | "closest"` of a texture or an [environment] (default
/// bilinear); an unknown name is an error at its place with a "did you mean".
TextureFilter read_texture_filter(TableReader& reader);

}  // namespace zs
