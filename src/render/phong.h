// render/phong: the colour of one camera-ray hit — ambient plus each light's term by the
// material's shading model (scene/shading_model), two-sided with a back material, hard shadows
// through the scene for the lights that cast them.
#pragma once

#include <vector>

#include <glm/vec3.hpp>

#include "accel/embree_scene.h"
#include "core/stats.h"
#include "render/coherent_shadow.h"
#include "render/footprint.h"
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
  uint64_t shadow_packets = 0;    ///< of packet shading (render/packet_shade): Embree packets
  uint64_t singular_normals = 0;  ///< hits where ∇f vanished and the normal is a fallback
  VolumeStats volume;             ///< marching, for camera rays and shadow rays alike
};

/// What shading reads besides the hit: the scene, its acceleration structure, and the opened
/// textures (null, with no ids, when no material has one).
struct ShadeContext {
  ShadeContext(const Scene& of, const EmbreeScene& tracer, const TextureCache* opened);

  const Scene& scene;
  const EmbreeScene& accel;
  const TextureCache* textures = nullptr;
  std::vector<int> material_texture;  ///< texture id per material, −1 for none
  const VolumeSet* volumes = nullptr;  ///< null when the scene has no volume
  const CoherentShadows* shadows = nullptr;  ///< shadow rays' restrictions per light, or null
  /// Shadow rays read the lights' brick spans (false: a probe tile without them,
  /// RenderOptions::brick_spans_probe; CoherentShadows::sources).
  bool light_spans = true;
  RayCone camera_cone;  ///< a camera sample's cone (render/footprint): the MIP level of textures
  // Per-render constants of every hit's shading, read once here instead of per hit.
  glm::dvec3 frame_origin{0};  ///< accel.frame_origin(): where spawned origins are rounded
  bool display = false;        ///< [render] shading_space = "display"
};

/// Shades `hit` seen along `direction` (unit) by a ray whose cone is `cone` (texture
/// footprints). Shadow rays start from the hit moved off the surface by its error bound, never
/// by a fixed epsilon.
ShadedSample shade(const ShadeContext& context, const SceneHit& hit, const glm::dvec3& direction,
                   ObjectStats& eval, ShadeStats& stats, const RayCone& cone);

// shade() in stages, so that a camera packet's hits can be shaded together
// (render/packet_shade) with the same arithmetic: (a) the surface point of the hit, (b) the
// point made ready for lighting, then per light (c) the shadow ray toward it and, if nothing
// blocks that, (d) the light's Phong term; (e) the sample.

/// Where a ray met a surface, in world space, whichever kind of object it was.
struct ShadingPoint {
  glm::dvec3 position{0};
  glm::dvec3 geometric_normal{0};  ///< unit; for implicits the ∇f direction
  glm::dvec3 shading_normal{0};    ///< unit; interpolated for smooth meshes
  double position_error = 0;
  int front_material = 0, back_material = 0;
  bool singular = false;
  glm::dvec3 object_position{0}, object_normal{0};  ///< for texture mappings
  bool has_uv = false;
  double uv_s = 0, uv_t = 0;  ///< the mesh's texture coordinates, t = 0 at the image top
  glm::dvec3 grad_u{0}, grad_v{0};  ///< object-space gradients of the mesh's (u, v)
  /// A mesh's vertex or face colour at the hit (linear RGB), which multiplies the diffuse colour.
  bool has_color = false;
  glm::dvec3 color{1};
};

/// (a) An implicit hit's point from its SurfacePoint (ImplicitObject::surface_at / surfaces_at).
ShadingPoint implicit_point(const ImplicitObject& object, const SurfacePoint& s);
/// (a) The same, written into `p` (which may hold another hit's point): the fields shading
/// reads of an implicit hit, and no mesh fields (no uv, no colour).
void implicit_point(const ImplicitObject& object, const SurfacePoint& s, ShadingPoint& p);
/// (a) A mesh hit's point; `frame_origin` is Embree's (EmbreeScene::frame_origin).
ShadingPoint mesh_point(const Scene& scene, const SceneHit& hit, const glm::dvec3& frame_origin);

/// A hit ready to be lit: its shading frame facing the viewer, material colours (textured),
/// where its shadow rays start, and the colour the lights add up to so far.
struct LitPoint {
  glm::dvec3 n{0}, ng{0};  ///< shading and geometric normal, on the viewer's side
  glm::dvec3 spawn{0};     ///< the hit moved off the surface: shadow and reflection rays' origin
  glm::dvec3 view{0};      ///< toward the viewer (−direction)
  glm::dvec3 diffuse{0}, ambient{0};
  const Material* material = nullptr;
  double depth = 0;        ///< the hit's ray t
  glm::dvec3 color{0};     ///< ambient, plus each light added so far
  bool display = false;    ///< [render] shading_space = "display": the sample is clamped to 1
};

/// (b) `surface` (of `hit`, seen along `direction` by a ray with cone `cone`) ready for
/// lighting; counts a singular normal.
LitPoint lit_point(const ShadeContext& context, const SceneHit& hit, const glm::dvec3& direction,
                   ShadingPoint& surface, ShadeStats& stats, const RayCone& cone);
/// (b) The same, written into `point` (every field; a packet's points are reused).
void lit_point(const ShadeContext& context, const SceneHit& hit, const glm::dvec3& direction,
               ShadingPoint& surface, ShadeStats& stats, const RayCone& cone, LitPoint& point);

/// (c) The shadow ray from a lit point toward a light.
struct LightRay {
  glm::dvec3 to_light{0};  ///< unit
  double distance = 0;     ///< to the light (∞ for a directional one)
  double n_dot_l = 0;
};
/// (c) The ray toward `light`, or false when the light is behind the surface (no shadow ray).
bool light_ray(const Light& light, const LitPoint& point, LightRay& ray);
/// (c) The shadow sources (ShadeContext::shadows) for rays toward scene light `light`, or null.
const PolynomialSource* const* light_sources(const ShadeContext& context, size_t light);
/// (d) Adds the light term (scene/shading_model's light_term, by the material's model) of
/// `light` along the unblocked `ray` (through volumes, if the light casts shadows) to point.color.
void add_light(const ShadeContext& context, const Light& light, const LightRay& ray,
               LitPoint& point, ShadeStats& stats);
/// (e) The shaded sample of a lit point (clamped to 1 in display values).
ShadedSample shaded_sample(const LitPoint& point);
/// (e) The same, written into `sample`.
void shaded_sample(const LitPoint& point, ShadedSample& sample);

/// Texture coordinates (s, t) of an object-space point for spherical mapping: s from the
/// longitude about +y, t from the polar angle (t = 0 at +y), both times `scale`.
void spherical_coordinates(const glm::dvec3& p, double scale, double& s, double& t);

/// Distance to move a point off a surface with normal n so that rounding it to float (as Embree
/// stores ray origins) cannot put it on the other side: Σ|n_i|·(error_i + 1 float ulp of p_i).
/// `p` is in Embree's frame (world − EmbreeScene::frame_origin), where the rounding happens.
double offset_distance(const glm::dvec3& p, const glm::dvec3& n, double position_error);

}  // namespace zs
