#include "scene/object_reader.h"

#include <fmt/format.h>

#include <filesystem>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <optional>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "core/text.h"
#include "scene/catalog.h"
#include "scene/scene_extent.h"
#include "scene/stereo_reader.h"
#include "scene/transform_reader.h"

// The object half of the scene schema, moved out of scene_file.cpp when catalog surfaces came.
// As there, each reader first reads every key it knows, then rejects unknown keys, then checks
// the combinations.

namespace zs {

namespace {

std::string format_vec3(const glm::dvec3& v) { return fmt::format("[{}, {}, {}]", v.x, v.y, v.z); }

std::vector<std::string> material_names(const std::map<std::string, MaterialDesc>& materials) {
  std::vector<std::string> names;
  for (const auto& [name, material] : materials) names.push_back(name);
  return names;
}

/// The camera `c` seen through `world_from_object`: a recommended view of a catalog surface
/// follows the object's transform.
CameraDesc transformed_camera(CameraDesc c, const glm::dmat4& world_from_object) {
  c.eye = glm::dvec3(world_from_object * glm::dvec4(c.eye, 1.0));
  c.target = glm::dvec3(world_from_object * glm::dvec4(c.target, 1.0));
  c.up = glm::dmat3(world_from_object) * c.up;
  return c;
}

}  // namespace

/// A file named in the scene, relative to the scene file's directory; an error at `name` if it
/// cannot be read.
std::string scene_relative_file(const Located<std::string>& name, const std::string& scene_path) {
  namespace fs = std::filesystem;
  fs::path p(name.value);
  if (p.is_relative()) p = fs::path(scene_path).parent_path() / p;
  std::error_code error;
  if (!fs::is_regular_file(p, error))
    fail(name.loc, fmt::format("cannot read '{}': {}", p.string(),
                               fs::exists(p, error) ? "not a regular file" : "no such file"));
  return p.string();
}

/// "float" or "double", else an error at the value.
Located<std::string> checked_precision(Located<std::string> precision) {
  if (precision.value != "float" && precision.value != "double")
    fail(precision.loc,
         fmt::format("unknown precision '{}'{}: use \"float\" or \"double\"", precision.value,
                     did_you_mean(precision.value, {"float", "double"})));
  return precision;
}

/// `strategy = "name"` or `strategy = { name = "...", option = number, ... }`.
StrategyDesc read_strategy(const TomlDocument& doc, const toml::node& node) {
  StrategyDesc strategy;
  if (node.is_string()) {
    strategy.name = read_string(doc, node, "'strategy'");
  } else if (const auto* table = node.as_table()) {
    bool named = false;
    for (const auto& [key, value] : entries_in_file_order(doc, *table)) {
      if (key->str() == "name") {
        strategy.name = read_string(doc, *value, "the strategy 'name'");
        named = true;
      } else if (key->str() == "precision") {
        strategy.precision = checked_precision(read_string(doc, *value, "'precision'"));
      } else {
        strategy.options[std::string(key->str())] =
            read_number(doc, *value, fmt::format("strategy option '{}'", key->str()));
      }
    }
    if (!named) {
      fail(doc.loc(node),
           "strategy table has no name: write { name = \"march-bisect\", <option> = <number> }");
    }
  } else {
    fail(doc.loc(node), fmt::format("expected a strategy name or a table {{ name = \"...\", "
                                    "<option> = <number> }} for 'strategy', got {}",
                                    type_name(node)));
  }
  if (strategy.name.value.empty()) fail(strategy.name.loc, "the strategy name is empty");
  return strategy;
}

CameraDesc read_camera(const TomlDocument& doc, const toml::table& table) {
  TableReader reader(doc, table, "[camera]");
  CameraDesc camera;
  camera.loc = reader.loc();
  if (auto eye = reader.vec3("eye")) camera.eye = eye->value;
  if (auto target = reader.vec3("target")) camera.target = target->value;
  if (auto up = reader.vec3("up")) camera.up = up->value;
  if (auto fov = reader.number("fov")) {
    if (!(fov->value > 0 && fov->value < 180)) {
      fail(fov->loc, fmt::format("fov must be between 0 and 180 degrees (both excluded), got {}",
                                 fov->value));
    }
    camera.fov = fov->value;
  }
  if (auto projection = reader.string("projection")) {
    const std::vector<std::string> names = {"perspective", "orthographic"};
    if (projection->value == "orthographic") {
      camera.orthographic = true;
    } else if (projection->value != "perspective") {
      fail(projection->loc, fmt::format("unknown projection '{}'{}: use 'perspective' or "
                                        "'orthographic'",
                                        projection->value, did_you_mean(projection->value, names)));
    }
  }
  if (auto height = reader.number("height")) {
    if (!(height->value > 0)) {
      fail(height->loc, fmt::format("height must be positive, got {}", height->value));
    }
    camera.height = height->value;
  }
  read_stereo(reader, camera);
  reader.reject_unknown();
  if (camera.stereo && camera.orthographic)
    fail(reader.key_loc("stereo"), "stereo needs a perspective camera: two orthographic views "
                                   "of a scene are the same image");

  check_camera_geometry(camera);  // again in build_scene, for every scene format
  return camera;
}

/// An error at `ref` unless it names a material in `materials`.
void check_material_ref(const Located<std::string>& ref,
                        const std::map<std::string, MaterialDesc>& materials) {
  if (materials.count(ref.value) != 0) return;
  if (materials.empty()) {
    fail(ref.loc,
         fmt::format("unknown material '{}' (no [material.NAME] table is defined)", ref.value));
  }
  fail(ref.loc, fmt::format("unknown material '{}'{}", ref.value,
                            did_you_mean(ref.value, material_names(materials))));
}

BoundsDesc read_bounds(const TomlDocument& doc, const toml::node& node) {
  TableReader reader(doc, read_table(doc, node, "'bounds'"), "bounds");
  BoundsDesc bounds;
  bounds.loc = doc.loc(node);
  const toml::node* box = reader.get("box");
  const toml::node* sphere = reader.get("sphere");
  reader.reject_unknown();
  if (box != nullptr && sphere != nullptr) {
    fail(bounds.loc, "bounds has both a box and a sphere: give one of them");
  }
  if (box == nullptr && sphere == nullptr) {
    fail(bounds.loc, "bounds needs box = [[x, y, z], [x, y, z]] or sphere = R");
  }
  if (box != nullptr) {
    const auto* corners = box->as_array();
    if (corners == nullptr || corners->size() != 2) {
      fail(doc.loc(*box), fmt::format("expected two corners [[x, y, z], [x, y, z]] for 'box', got "
                                      "{}",
                                      corners ? fmt::format("{} elements", corners->size())
                                              : std::string(type_name(*box))));
    }
    bounds.kind = BoundsDesc::Kind::box;
    bounds.lo = read_vec3(doc, (*corners)[0], "the lower corner of 'box'").value;
    bounds.hi = read_vec3(doc, (*corners)[1], "the upper corner of 'box'").value;
    for (int axis = 0; axis < 3; ++axis) {
      if (!(bounds.lo[axis] < bounds.hi[axis])) {
        fail(doc.loc(*box), fmt::format("box lower corner {} must be below the upper corner {} on "
                                        "every axis ({}: {} is not below {})",
                                        format_vec3(bounds.lo), format_vec3(bounds.hi), "xyz"[axis],
                                        bounds.lo[axis], bounds.hi[axis]));
      }
    }
  } else {
    const Located<double> radius = read_number(doc, *sphere, "'sphere'");
    if (!(radius.value > 0)) {
      fail(radius.loc, fmt::format("sphere radius must be positive, got {}", radius.value));
    }
    bounds.kind = BoundsDesc::Kind::sphere;
    bounds.radius = radius.value;
  }
  return bounds;
}

ObjectDesc read_object(const TomlDocument& doc, const toml::table& table, size_t index,
                       std::map<std::string, MaterialDesc>& materials) {
  TableReader reader(doc, table, "[[object]]");
  ObjectDesc object;
  object.loc = reader.loc();

  const auto name = reader.string("name");
  object.name = name ? name->value : fmt::format("object {}", index + 1);
  // How messages name the object: "object 'torus'", or "object 3" when it has no name.
  const std::string display = name ? fmt::format("object '{}'", name->value) : object.name;

  const auto surface = reader.string("surface");
  if (auto mesh = reader.string("mesh")) {
    mesh->value = scene_relative_file(*mesh, doc.path());
    object.mesh = *mesh;
  }
  if (auto shading = reader.string("shading")) {
    if (shading->value != "smooth" && shading->value != "flat")
      fail(shading->loc,
           fmt::format("unknown shading '{}'{}: use \"smooth\" or \"flat\"", shading->value,
                       did_you_mean(shading->value, {"smooth", "flat"})));
    if (!object.mesh) fail(shading->loc, "'shading' applies to mesh objects only");
    object.flat_shading = shading->value == "flat";
  }
  const toml::node* equation = reader.get("equation");
  if (equation != nullptr) {
    object.equation.value = read_string(doc, *equation, "'equation'").value;
    object.equation.loc = doc.string_contents_loc(*equation);
  }
  if (const toml::table* params = reader.table("params")) {
    for (const auto& [key, value] : entries_in_file_order(doc, *params)) {
      object.params[std::string(key->str())] =
          read_number(doc, *value, fmt::format("parameter '{}'", key->str()));
    }
  }
  if (const toml::node* bounds = reader.get("bounds")) object.bounds = read_bounds(doc, *bounds);
  if (const toml::node* strategy = reader.get("strategy")) {
    object.strategy = read_strategy(doc, *strategy);
  }
  object.material = reader.string("material");
  if (object.material) check_material_ref(*object.material, materials);
  if (const toml::node* transform = reader.get("transform"))
    object.world_from_object = read_transform(doc, *transform);
  reader.reject_unknown();

  if (object.mesh) {
    // A mesh brings its own geometry: what only implicit surfaces take is a mistake here.
    for (const char* key : {"surface", "equation", "params", "bounds", "strategy"})
      if (reader.table().contains(key))
        fail(reader.key_loc(key),
             fmt::format("{} is a mesh; '{}' applies to implicit surfaces only", display, key));
    return object;
  }
  if (surface) {
    if (equation != nullptr)
      fail(reader.key_loc("equation"),
           fmt::format("{} takes its equation from surface '{}': give 'surface' or 'equation', "
                       "not both",
                       display, surface->value));
    // The entry's equation keeps its place in surfaces/<id>.toml, so that an error in it points
    // there; the parameters the scene sets are checked against the entry's ranges.
    const CatalogEntry entry = load_catalog_entry(surface->value, surface->loc);
    object.surface = entry.id;
    if (!name) object.name = entry.id;
    object.equation = entry.equation;
    object.params = resolve_located_params(entry, object.params);
    if (object.bounds.kind == BoundsDesc::Kind::none) object.bounds = entry.bounds;
    if (!object.material && entry.material) {
      // The entry's look, under names a scene file is unlikely to use; one copy per entry.
      const std::string front = "surface:" + entry.id;
      if (entry.back_material && materials.count(entry.material->back->value) == 0)
        materials.emplace(entry.material->back->value, *entry.back_material);
      if (materials.count(front) == 0) materials.emplace(front, *entry.material);
      object.material = Located<std::string>{front, surface->loc};
    }
    if (entry.camera)
      object.surface_camera = transformed_camera(*entry.camera, object.world_from_object);
    return object;
  }
  if (equation == nullptr)
    fail(object.loc, fmt::format("{} has no equation (or surface = \"<catalog id>\", or mesh = "
                                 "\"file.off\")",
                                 display));
  if (object.bounds.kind == BoundsDesc::Kind::none) {
    fail(object.loc, fmt::format("{} has no bounds: add bounds = {{ box = [[-2,-2,-2],[2,2,2]] }} "
                                 "or {{ sphere = 2 }}",
                                 display));
  }
  return object;
}

}  // namespace zs
