// scene/scene: a checked SceneDesc turned into what the renderer uses — compiled objects with
// their strategies, resolved materials and lights. Everything that can be wrong in a scene file
// is reported while building this, before any pixel is traced.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "geom/implicit.h"
#include "geom/mesh.h"
#include "geom/volume.h"
#include "scene/scene_desc.h"
#include "scene/shading_model.h"

namespace zs {

/// A material's ambient coefficient per unit of its diffuse colour, unless the scene gives one:
/// materials (scene), their textured points (render/phong) and lit volumes (render/volume).
inline constexpr double ambient_per_diffuse = 0.15;

/// A material: coefficients per colour channel and the shading model that uses them.
struct Material {
  std::string name;
  const ShadingModel* model = &phong_model();
  glm::dvec3 ambient{0.12};
  glm::dvec3 diffuse{0.8};
  glm::dvec3 specular{0.4};
  double shininess = 40;
  glm::dvec3 reflect{0};  ///< mirror reflectance per channel
  /// An image that multiplies `diffuse` (and `ambient`, unless the file set it).
  std::optional<TextureDesc> diffuse_texture;
  bool ambient_follows_texture = true;
};

/// A point light at `position`, or a directional light shining along `direction` (unit).
struct Light {
  bool directional = false;
  glm::dvec3 position{0};
  glm::dvec3 direction{0, -1, 0};
  glm::dvec3 radiance{1};  ///< colour × intensity
  bool shadows = true;     ///< casts shadow rays ([render] shadows and the light's own switch)
};

/// A triangle mesh placed in the scene. The mesh itself is shared by every object that names
/// the same file.
struct MeshObject {
  std::string name;
  std::shared_ptr<const TriangleMesh> mesh;
  glm::dmat4 world_from_object{1.0};
  glm::dmat3 normal_to_world{1.0};  ///< (M⁻¹)ᵀ of the linear part
  bool flat = false;                ///< face normals instead of interpolated vertex normals
  int front_material = 0;
  int back_material = 1;
};

/// Command-line settings that replace the scene file's.
struct SceneOverrides {
  std::optional<int> width, height, samples;
  std::optional<std::string> strategy;  ///< replaces every object's strategy (its options kept
                                        ///< only when the name stays the same)
  std::optional<std::string> precision;  ///< "float" or "double" for every object
  /// Options for the overriding strategy, replacing what the file set (e.g. a sweep's step).
  std::map<std::string, double> strategy_options;
  /// Every object's brick resolution (geom/bricks: a power of two, 0 for none) instead of
  /// what pays for its strategy (automatic_brick_resolution).
  std::optional<int> bricks;
};

/// A scene ready to render.
struct Scene {
  SceneDesc desc;  ///< as read (render settings and camera are used directly)
  std::vector<Material> materials;  ///< 0, 1: default outside and inside
  std::vector<Light> lights;
  std::vector<std::unique_ptr<ImplicitObject>> objects;
  std::vector<MeshObject> meshes;
  std::vector<Volume> volumes;  ///< [[volume]]s: densities seen through transfer functions
  std::vector<std::string> warnings;  ///< choices made while building, e.g. estimated bounds
};

/// Compiles every object and resolves names. Throws zs::Error at the offending location.
Scene build_scene(SceneDesc desc, const SceneOverrides& overrides = {});

/// Gives a built scene another camera without rebuilding its objects (zeroset view between
/// frames): `desc.camera` and, for a scene without [[light]]s, the default lights that follow the
/// camera. The same scene as build_scene with that camera in the file.
void set_scene_camera(Scene& scene, const CameraDesc& camera);

/// The strategy as written plus defaults, e.g. "march-bisect step=0.0117 tolerance=…".
std::string describe_strategy(const std::string& name, const StrategyOptions& options);

}  // namespace zs
