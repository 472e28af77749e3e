// render/phong: the colour of one camera-ray hit — Phong per colour channel (ambient, diffuse,
// specular, shininess), two-sided with a back material, hard shadows through the scene.
#pragma once

#include <vector>

#include <glm/vec3.hpp>

#include "accel/embree_scene.h"
#include "core/stats.h"
#include "render/coherent_shadow.h"
#include "render/texture.h"
#include "render/volume.h"
#include "scene/scene.h"

namespace zs {

/// The local shading of a hit, and where a mirror-reflection ray would start.
struct ShadedSample {
  glm::dvec3 color{0};   ///< linear RGB from the lights (no reflection yet)
  glm::dvec3 normal{0};  ///< world shading normal, facing the viewer
  double depth = 0;      ///< ray t of the hit (unit direction: distance from the eye)
  glm::dvec3 reflect{0};          ///< the material's mirror reflectance
  glm::dvec3 spawn_origin{0};     ///< the hit moved off the surface, on the viewer's side
};

/// Counters of the shading pass.
struct ShadeStats {
  uint64_t shadow_rays = 0;
  uint64_t singular_normals = 0;  ///< hits where ∇f vanished and the normal is a fallback
  VolumeStats volume;             ///< marching, for camera rays and shadow rays alike
};

/// What shading reads besides the hit: the scene, its acceleration structure, and the opened
/// textures (null, with no ids, when no material has one).
struct ShadeContext {
  const Scene& scene;
  const EmbreeScene& accel;
  const TextureCache* textures = nullptr;
  std::vector<int> material_texture;  ///< texture id per material, −1 for none
  const VolumeSet* volumes = nullptr;  ///< null when the scene has no volume
  const CoherentShadows* shadows = nullptr;  ///< shadow rays' restrictions per light, or null
};

/// Shades `hit` seen along `direction` (unit). Shadow rays start from the hit moved off the
/// surface by its error bound, never by a fixed epsilon.
ShadedSample shade(const ShadeContext& context, const SceneHit& hit, const glm::dvec3& direction,
                   ObjectStats& eval, ShadeStats& stats);

/// Texture coordinates (s, t) of an object-space point for spherical mapping: s from the
/// longitude about +y, t from the polar angle (t = 0 at +y), both times `scale`.
void spherical_coordinates(const glm::dvec3& p, double scale, double& s, double& t);

/// Distance to move a point off a surface with normal n so that rounding it to float (as Embree
/// stores ray origins) cannot put it on the other side: Σ|n_i|·(error_i + 1 float ulp of p_i).
/// `p` is in Embree's frame (world − EmbreeScene::frame_origin), where the rounding happens.
double offset_distance(const glm::dvec3& p, const glm::dvec3& n, double position_error);

}  // namespace zs
