// scene/material_reader: one reader for the keys every material has (docs/scene-format.md).
#include "scene/material_reader.h"

#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/text.h"
#include "scene/object_reader.h"
#include "scene/shading_model.h"

namespace zs {
namespace {

/// `{ texture = "file", mapping = "uv" | "spherical" | "triplanar", scale = s, filter = "…" }`.
TextureDesc read_texture(const TomlDocument& doc, const toml::table& table) {
  TableReader reader(doc, table, "texture");
  TextureDesc texture;
  texture.loc = reader.loc();
  auto file = reader.string("texture");
  if (!file) fail(texture.loc, "a texture table needs texture = \"file.png\"");
  file->value = scene_relative_file(*file, doc.path());
  texture.path = *file;
  if (auto mapping = reader.string("mapping")) {
    const std::vector<std::string> names = {"uv", "spherical", "triplanar"};
    if (mapping->value == "uv") texture.mapping = TextureDesc::Mapping::uv;
    else if (mapping->value == "spherical") texture.mapping = TextureDesc::Mapping::spherical;
    else if (mapping->value == "triplanar") texture.mapping = TextureDesc::Mapping::triplanar;
    else
      fail(mapping->loc, fmt::format("unknown mapping '{}'{}: use uv, spherical or triplanar",
                                     mapping->value, did_you_mean(mapping->value, names)));
  }
  if (auto scale = reader.number("scale")) {
    if (!(scale->value > 0)) fail(scale->loc, "a texture scale must be positive");
    // Texture coordinates are position × scale: bounded both ways, so neither overflows nor
    // collapses to one texel.
    if (!(scale->value >= 1 / kMaxSceneQuantity && scale->value <= kMaxSceneQuantity))
      fail(scale->loc, fmt::format("a texture scale must be in [{:.0e}, {:.0e}], got {}",
                                   1 / kMaxSceneQuantity, kMaxSceneQuantity, scale->value));
    texture.scale = scale->value;
  }
  texture.filter = read_texture_filter(reader);
  reader.reject_unknown();
  return texture;
}

}  // namespace

TextureFilter read_texture_filter(TableReader& reader) {
  auto filter = reader.string("filter");
  if (!filter) return TextureFilter::bilinear;
  const std::vector<std::string> names = {"bilinear", "bicubic", "closest"};
  if (filter->value == "bilinear") return TextureFilter::bilinear;
  if (filter->value == "bicubic") return TextureFilter::bicubic;
  if (filter->value == "closest") return TextureFilter::closest;
  fail(filter->loc, fmt::format("unknown filter '{}'{}: use bilinear, bicubic or closest",
                                filter->value, did_you_mean(filter->value, names)));
}

void read_material_keys(TableReader& reader, MaterialDesc& material) {
  const TomlDocument& doc = reader.doc();
  if (const toml::node* diffuse = reader.get("diffuse")) {
    if (diffuse->is_table()) {
      material.diffuse_texture = read_texture(doc, *diffuse->as_table());
      material.diffuse = glm::dvec3(1);  // the texture gives the colour
    } else {
      material.diffuse = nonnegative(read_vec3(doc, *diffuse, "'diffuse'"), "diffuse");
    }
  }
  if (auto ambient = reader.vec3("ambient")) material.ambient = nonnegative(*ambient, "ambient");
  if (auto specular = reader.vec3("specular")) material.specular = nonnegative(*specular, "specular");
  if (auto shininess = reader.number("shininess")) {
    if (shininess->value < 0)
      fail(shininess->loc, fmt::format("shininess must not be negative, got {}", shininess->value));
    if (shininess->value > kMaxSceneQuantity)
      fail(shininess->loc, fmt::format("shininess = {} is above the limit of {:.0e}",
                                       shininess->value, kMaxSceneQuantity));
    material.shininess = shininess->value;
  }
  if (auto model = reader.string("model")) {
    if (!find_shading_model(model->value)) {
      std::vector<std::string> names;
      std::string list;
      for (const ShadingModel* m : shading_models()) {
        names.emplace_back(m->name);
        list += fmt::format("{}{}", list.empty() ? "" : ", ", m->name);
      }
      fail(model->loc, fmt::format("unknown shading model '{}'{}: use {}", model->value,
                                   did_you_mean(model->value, names), list));
    }
    material.model = *model;
  }
  if (const toml::node* reflect = reader.get("reflect")) {
    const Vec3Value value = reflect->is_array()
                                ? read_vec3(doc, *reflect, "'reflect'")
                                : Vec3Value{glm::dvec3(read_number(doc, *reflect, "'reflect'").value),
                                            doc.loc(*reflect), {}};
    for (int i = 0; i < 3; ++i)
      if (!(value.value[i] >= 0 && value.value[i] <= 1))
        fail(value.loc, fmt::format("reflect must be between 0 and 1, got {}", value.value[i]));
    material.reflect = value.value;
  }
}

}  // namespace zs
