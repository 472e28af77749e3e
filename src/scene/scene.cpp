#include "scene/scene.h"

#include <cmath>
#include <unordered_map>

#include <fmt/format.h>
#include <glm/geometric.hpp>

#include "core/text.h"
#include "math/transform.h"
#include "scene/scene_extent.h"
#include "scene/scene_file.h"
#include "scene/volume_scene.h"

namespace zs {
namespace {

constexpr const char* default_strategy = "march-bisect";

Material resolve_material(const MaterialDesc& d) {
  Material m;
  m.name = d.name;
  // read_material_keys refused unknown names; a SceneDesc built in code gets the same check.
  m.model = find_shading_model(d.model.value);
  if (!m.model) fail(d.model.loc, fmt::format("unknown shading model '{}'", d.model.value));
  m.diffuse = d.diffuse;
  // Ambient follows the diffuse colour unless given, so a scene sets one colour per material.
  m.ambient = d.ambient ? *d.ambient : ambient_per_diffuse * d.diffuse;
  m.specular = d.specular;
  m.shininess = d.shininess;
  m.reflect = d.reflect;
  m.diffuse_texture = d.diffuse_texture;
  m.ambient_follows_texture = !d.ambient;
  return m;
}

Material builtin_material(const std::string& name, const glm::dvec3& diffuse) {
  MaterialDesc d;
  d.name = name;
  d.diffuse = diffuse;
  return resolve_material(d);
}

/// Two lights placed relative to the camera when the file has none: a key light above and to
/// the right of the eye, and a dimmer fill from the left.
std::vector<Light> default_lights(const CameraDesc& camera) {
  const glm::dvec3 w = unit_vector(camera.eye - camera.target);
  const glm::dvec3 u = unit_vector(glm::cross(unit_vector(camera.up), w));
  const glm::dvec3 v = glm::cross(w, u);
  const double distance = glm::length(camera.eye - camera.target);
  Light key, fill;
  key.position = camera.target + distance * (0.6 * u + 0.8 * v + 0.7 * w);
  key.radiance = glm::dvec3(0.85);
  fill.position = camera.target + distance * (-0.9 * u + 0.1 * v + 0.5 * w);
  fill.radiance = glm::dvec3(0.3);
  return {key, fill};
}

Light resolve_light(const LightDesc& d) {
  Light l;
  l.directional = d.directional;
  l.position = d.position;
  l.direction = unit_vector(d.direction);
  l.radiance = d.color * d.intensity;
  l.shadows = d.shadows;
  return l;
}

Bounds resolve_bounds(const BoundsDesc& d) {
  return d.kind == BoundsDesc::Kind::sphere ? Bounds::sphere(d.radius) : Bounds::box(d.lo, d.hi);
}

/// Looks the strategy up and checks its options against their specs.
std::shared_ptr<const RootFinder> make_finder(const StrategyDesc& desc, const std::string& object,
                                              const expr::Tape& field, const Bounds& bounds,
                                              Precision precision, std::string& label,
                                              std::vector<std::string>& warnings,
                                              StrategyOptions& resolved,
                                              const StrategyInfo*& chosen) {
  const std::string& name = desc.name.value.empty() ? default_strategy : desc.name.value;
  const StrategyInfo* info = find_strategy(name);
  if (!info)
    fail(desc.name.loc,
         fmt::format("unknown strategy '{}'{}", name, did_you_mean(name, strategy_names())));
  chosen = info;
  if (const std::string why = info->cannot_serve(field); !why.empty())
    fail(desc.name.loc, fmt::format("object '{}': {}", object, why));
  std::map<std::string, double> given;
  for (const auto& [option, value] : desc.options) {
    const OptionSpec* spec = info->find_option(option);
    if (!spec) {
      std::vector<std::string> names;
      for (const auto& s : info->options) names.push_back(s.name);
      fail(value.loc, fmt::format("strategy '{}' has no option '{}'{}", name, option,
                                  did_you_mean(option, names)));
    }
    if (!(value.value >= spec->min && value.value <= spec->max))
      fail(value.loc, fmt::format("option '{}' of '{}' must be in [{}, {}], got {}", option, name,
                                  spec->min, spec->max, value.value));
    if (spec->integer && value.value != std::floor(value.value))
      fail(value.loc, fmt::format("option '{}' of '{}' must be a whole number, got {}", option,
                                  name, value.value));
    given[option] = value.value;
  }
  StrategyContext context;
  context.bounds_diagonal = bounds.diagonal();
  context.box_lo = bounds.lo;
  context.box_hi = bounds.hi;
  context.field = &field;
  context.precision = precision;
  context.warnings = &warnings;
  resolved = info->resolve(given, context);
  StrategyOptions picked;
  context.chosen = &picked;
  auto finder = info->create(resolved, context);
  // An option left to the strategy (0: estimate) is shown and checked with the value it chose.
  for (const auto& [option, value] : picked) resolved[option] = value;
  label = describe_strategy(name, resolved) + " precision=" + to_string(precision);
  return finder;
}

}  // namespace

void set_scene_camera(Scene& scene, const CameraDesc& camera) {
  scene.desc.camera = camera;
  if (!scene.desc.lights.empty()) return;
  scene.lights = default_lights(camera);
  if (!scene.desc.render.shadows)
    for (Light& l : scene.lights) l.shadows = false;
}

std::string describe_strategy(const std::string& name, const StrategyOptions& options) {
  std::string out = name;
  for (const auto& [option, value] : options) out += fmt::format(" {}={:.6g}", option, value);
  return out;
}

Scene build_scene(SceneDesc desc, const SceneOverrides& overrides) {
  Scene scene;
  if (overrides.width) desc.render.width = *overrides.width;
  if (overrides.height) desc.render.height = *overrides.height;
  if (overrides.samples) desc.render.samples = *overrides.samples;
  if ((overrides.width || overrides.height) &&
      std::int64_t{desc.render.width} * desc.render.height > kMaxImagePixels)
    fail(SourceLoc{overrides.width ? "--width" : "--height"},
         pixel_limit_message(desc.render.width, desc.render.height));

  std::unordered_map<std::string, int> material_index;
  // Index 0 and 1: what an object without a material shows outside and inside, warm against
  // cool so the two sides of a surface are told apart at a glance (as SURFER does).
  scene.materials.push_back(builtin_material("default", {0.85, 0.55, 0.22}));
  scene.materials.push_back(builtin_material("default-back", {0.22, 0.42, 0.8}));
  for (const auto& [name, m] : desc.materials) {
    material_index[name] = static_cast<int>(scene.materials.size());
    scene.materials.push_back(resolve_material(m));
  }
  auto index_of = [&](const Located<std::string>& name) {
    auto it = material_index.find(name.value);
    if (it == material_index.end()) {
      std::vector<std::string> names;
      for (const auto& [n, i] : material_index) names.push_back(n);
      fail(name.loc, fmt::format("unknown material '{}'{}", name.value, did_you_mean(name.value, names)));
    }
    return it->second;
  };

  if (desc.lights.empty()) {
    scene.lights = default_lights(desc.camera);
  } else {
    for (const auto& l : desc.lights) scene.lights.push_back(resolve_light(l));
  }
  if (!desc.render.shadows)
    for (Light& l : scene.lights) l.shadows = false;

  // Each mesh file is read once however many objects use it (they share it, and the
  // acceleration structure instances it).
  std::map<std::string, std::shared_ptr<const TriangleMesh>> mesh_files;
  auto materials_of = [&](const ObjectDesc& o, int& front, int& back) {
    front = 0;
    back = 1;
    if (!o.material) return;
    front = index_of(*o.material);
    const auto& m = desc.materials.at(o.material->value);
    back = m.back ? index_of(*m.back) : front;
  };

  for (const auto& o : desc.objects) {
    if (o.mesh) {
      auto& file = mesh_files[o.mesh->value];
      if (!file) file = std::make_shared<const TriangleMesh>(load_mesh(o.mesh->value));
      MeshObject m;
      m.name = o.name;
      m.mesh = file;
      m.world_from_object = o.world_from_object;
      m.normal_to_world = normal_matrix(o.world_from_object);
      m.flat = o.flat_shading;
      materials_of(o, m.front_material, m.back_material);
      scene.meshes.push_back(std::move(m));
      continue;
    }
    expr::Params params;
    for (const auto& [name, value] : o.params) params[name] = value.value;
    expr::Tape field = expr::compile(o.equation.value, o.equation.loc, params);
    const Bounds bounds = resolve_bounds(o.bounds);

    StrategyDesc strategy = o.strategy ? *o.strategy : desc.render.strategy;
    if (overrides.strategy && *overrides.strategy != strategy.name.value) {
      strategy = StrategyDesc{};
      strategy.name.value = *overrides.strategy;
      strategy.name.loc = SourceLoc{"--strategy"};
    }
    for (const auto& [option, value] : overrides.strategy_options)
      strategy.options[option] = Located<double>{value, SourceLoc{"--" + option}};
    std::string precision = desc.render.precision.value;
    if (strategy.precision) precision = strategy.precision->value;
    if (overrides.precision) precision = *overrides.precision;
    std::string label;
    std::vector<std::string> warnings;
    StrategyOptions options;
    const StrategyInfo* info = nullptr;
    auto finder = make_finder(strategy, o.name, field, bounds,
                              precision == "float" ? Precision::single : Precision::double_, label,
                              warnings, options, info);
    for (const auto& w : warnings) scene.warnings.push_back(fmt::format("object '{}': {}", o.name, w));
    auto object = std::make_unique<ImplicitObject>(o.name, std::move(field), bounds,
                                                   std::move(finder), label, o.world_from_object);
    object->strategy = info;
    object->strategy_options = std::move(options);
    object->precision = precision == "float" ? Precision::single : Precision::double_;
    materials_of(o, object->front_material, object->back_material);
    // Interval culling (geom/bricks): what pays for the strategy unless the command says.
    object->set_bricks(overrides.bricks.value_or(
        automatic_brick_resolution(object->strategy, object->precision,
                                   object->field().size())));
    scene.objects.push_back(std::move(object));
  }
  scene.volumes = build_volumes(desc.volumes, scene.warnings);
  check_scene_extent(scene, desc);  // what float and double can hold (scene/scene_extent.h)
  scene.desc = std::move(desc);
  return scene;
}

}  // namespace zs
