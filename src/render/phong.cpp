#include "render/phong.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

namespace zs {
namespace {

/// The texture-mapping fields of a mesh hit (object position and normal, UV and its
/// gradients), which shading reads only for a textured material.
void mesh_texture_fields(const Scene& scene, const SceneHit& hit, ShadingPoint& s) {
  const TriangleMesh& mesh = *scene.meshes[hit.object].mesh;
  const uint32_t* corner = &mesh.indices[3 * static_cast<size_t>(hit.triangle)];
  const glm::dvec3 p0(mesh.positions[corner[0]]), p1(mesh.positions[corner[1]]),
      p2(mesh.positions[corner[2]]);
  const double w = 1.0 - hit.u - hit.v;
  s.object_position = w * p0 + static_cast<double>(hit.u) * p1 + static_cast<double>(hit.v) * p2;
  s.object_normal = glm::normalize(glm::cross(p1 - p0, p2 - p0));
  if (!mesh.uvs.empty()) {
    const glm::dvec2 uv0(mesh.uvs[corner[0]]), uv1(mesh.uvs[corner[1]]), uv2(mesh.uvs[corner[2]]);
    const glm::dvec2 uv = w * uv0 + static_cast<double>(hit.u) * uv1 + static_cast<double>(hit.v) * uv2;
    s.has_uv = true;
    s.uv_s = uv.x;
    s.uv_t = 1 - uv.y;  // UV v grows upwards, image rows downwards
    triangle_uv_gradients(p0, p1, p2, uv0, uv1, uv2, s.grad_u, s.grad_v);
  }
}

/// Object-space vectors spanning the footprint of a textured hit: the cone's ellipse on the
/// surface (render/footprint), carried into the object's coordinates.
struct SurfaceFootprint {
  glm::dvec3 dpdx{0}, dpdy{0};
};

SurfaceFootprint surface_footprint_at(const Scene& scene, const SceneHit& hit,
                                      const glm::dvec3& direction, const ShadingPoint& p,
                                      double distance, const RayCone& cone) {
  SurfaceFootprint f;
  if (cone.empty()) return f;
  glm::dvec3 dpdx, dpdy;
  surface_footprint(direction, p.geometric_normal, cone.width_at(distance), dpdx, dpdy);
  const glm::dmat4& world_from_object = hit.kind == SceneHit::Kind::mesh
                                            ? scene.meshes[hit.object].world_from_object
                                            : scene.objects[hit.object]->world_from_object();
  const glm::dmat3 object_from_world = glm::inverse(glm::dmat3(world_from_object));
  f.dpdx = object_from_world * dpdx;
  f.dpdy = object_from_world * dpdy;
  return f;
}

/// A coloured mesh's colour at the hit: the triangle's face colour; else its vertex colours,
/// interpolated barycentrically on smooth meshes and their mean on flat-shaded ones.
void mesh_color(const MeshObject& object, const SceneHit& hit, ShadingPoint& s) {
  const TriangleMesh& mesh = *object.mesh;
  const size_t triangle = static_cast<size_t>(hit.triangle);
  if (!mesh.face_colors.empty()) {
    s.has_color = true;
    s.color = glm::dvec3(mesh.face_colors[triangle]);
    return;
  }
  if (mesh.colors.empty()) return;
  const uint32_t* corner = &mesh.indices[3 * triangle];
  const glm::dvec3 c0(mesh.colors[corner[0]]), c1(mesh.colors[corner[1]]), c2(mesh.colors[corner[2]]);
  s.has_color = true;
  if (object.flat) {
    s.color = (c0 + c1 + c2) / 3.0;
  } else {
    const double u = hit.u, v = hit.v;
    s.color = (1.0 - u - v) * c0 + u * c1 + v * c2;
  }
}

/// The texture's colour at a surface point, by the material's mapping, filtered over `f`.
glm::dvec3 texture_color(const TextureCache& textures, int id, const TextureDesc& desc,
                         const ShadingPoint& p, const SurfaceFootprint& f) {
  using Mapping = TextureDesc::Mapping;
  Mapping mapping = desc.mapping;
  if (mapping == Mapping::automatic) mapping = p.has_uv ? Mapping::uv : Mapping::spherical;
  if (mapping == Mapping::uv && !p.has_uv) mapping = Mapping::spherical;
  const TextureFilter filter = desc.filter;
  switch (mapping) {
    case Mapping::uv: {
      // t = 1 − v: its gradient is −∇v.
      const TextureFootprint d =
          footprint_of(desc.scale * p.grad_u, -desc.scale * p.grad_v, f.dpdx, f.dpdy);
      return textures.lookup(id, p.uv_s * desc.scale, p.uv_t * desc.scale, TextureWrap::periodic,
                             filter, d);
    }
    case Mapping::spherical: {
      double s, t;
      spherical_coordinates(p.object_position, desc.scale, s, t);
      glm::dvec3 grad_s, grad_t;
      spherical_gradients(p.object_position, desc.scale, grad_s, grad_t);
      return textures.lookup(id, s, t, TextureWrap::periodic, filter,
                             footprint_of(grad_s, grad_t, f.dpdx, f.dpdy));
    }
    case Mapping::triplanar:
    case Mapping::automatic: {
      // Three projections along the axes, blended by how much the normal faces each; each
      // projection's (s, t) moves with two components of the footprint.
      const glm::dvec3 q = p.object_position * desc.scale;
      const glm::dvec3 dx = f.dpdx * desc.scale, dy = f.dpdy * desc.scale;
      glm::dvec3 w = glm::abs(p.object_normal);
      w = w * w * w * w;
      w /= (w.x + w.y + w.z);
      return w.x * textures.lookup(id, q.z, 1 - q.y, TextureWrap::periodic, filter,
                                   {dx.z, -dx.y, dy.z, -dy.y}) +
             w.y * textures.lookup(id, q.x, 1 - q.z, TextureWrap::periodic, filter,
                                   {dx.x, -dx.z, dy.x, -dy.z}) +
             w.z * textures.lookup(id, q.x, 1 - q.y, TextureWrap::periodic, filter,
                                   {dx.x, -dx.y, dy.x, -dy.y});
    }
  }
  return glm::dvec3(1);
}

}  // namespace

double offset_distance(const glm::dvec3& p, const glm::dvec3& n, double position_error) {
  // A float keeps 24 significant bits: rounding x to float moves it by at most |x|·2^-24;
  // 2^-23 leaves a factor of two for the transform into object space.
  constexpr double float_ulp = 1.0 / (1 << 23);
  double d = 0;
  for (int i = 0; i < 3; ++i) d += std::abs(n[i]) * (position_error + std::abs(p[i]) * float_ulp);
  // The smallest normal float keeps the offset meaningful at the origin.
  return d + std::numeric_limits<float>::min();
}

void spherical_coordinates(const glm::dvec3& p, double scale, double& s, double& t) {
  const double r = glm::length(p);
  s = (0.5 + std::atan2(p.z, p.x) / (2 * M_PI)) * scale;
  t = (r > 0 ? std::acos(std::clamp(p.y / r, -1.0, 1.0)) / M_PI : 0.5) * scale;
}

ShadeContext::ShadeContext(const Scene& of, const EmbreeScene& tracer, const TextureCache* opened)
    : scene(of),
      accel(tracer),
      textures(opened),
      frame_origin(tracer.frame_origin()),
      display(of.desc.render.shading_space == RenderDesc::ShadingSpace::display) {}

void implicit_point(const ImplicitObject& object, const SurfacePoint& s, ShadingPoint& p) {
  p.position = s.position;
  p.geometric_normal = p.shading_normal = s.normal;
  p.position_error = s.position_error;
  p.front_material = object.front_material;
  p.back_material = object.back_material;
  p.singular = s.singular;
  p.object_position = s.object_position;
  p.object_normal = s.object_normal;
  // What only meshes set: shading reads uv and colour only where these say so.
  p.has_uv = false;
  p.has_color = false;
}

ShadingPoint implicit_point(const ImplicitObject& object, const SurfacePoint& s) {
  ShadingPoint p;
  implicit_point(object, s, p);
  return p;
}

ShadingPoint mesh_point(const Scene& scene, const SceneHit& hit, const glm::dvec3& frame_origin) {
  const MeshObject& object = scene.meshes[hit.object];
  const TriangleMesh& mesh = *object.mesh;
  const uint32_t* corner = &mesh.indices[3 * static_cast<size_t>(hit.triangle)];
  const glm::dvec3 p0(mesh.positions[corner[0]]), p1(mesh.positions[corner[1]]),
      p2(mesh.positions[corner[2]]);
  ShadingPoint s;
  s.position = hit.origin + hit.root.t * hit.direction;
  s.geometric_normal = glm::normalize(object.normal_to_world * glm::cross(p1 - p0, p2 - p0));
  s.shading_normal = s.geometric_normal;
  if (!object.flat && !mesh.normals.empty()) {
    const double w = 1.0 - hit.u - hit.v;
    const glm::dvec3 n = w * glm::dvec3(mesh.normals[corner[0]]) +
                         static_cast<double>(hit.u) * glm::dvec3(mesh.normals[corner[1]]) +
                         static_cast<double>(hit.v) * glm::dvec3(mesh.normals[corner[2]]);
    const glm::dvec3 world = object.normal_to_world * n;
    // glm::length, then glm::normalize (v · (1 / √(v·v))), with the square root taken once.
    const double root = std::sqrt(glm::dot(world, world));
    if (root > 0) s.shading_normal = world * (1.0 / root);
  }
  // Embree intersects in float: t and the hit are good to a few float ulps of the coordinates
  // involved (the hit in Embree's frame and the ray's travel to it); 32 ulps leaves room for the
  // instance transform.
  constexpr double float_epsilon = 1.0 / (1 << 24);
  const glm::dvec3 a = glm::abs(s.position - frame_origin);
  s.position_error = 32 * float_epsilon *
                     (std::max({a.x, a.y, a.z}) + hit.root.t * glm::length(hit.direction));
  s.front_material = object.front_material;
  s.back_material = object.back_material;
  mesh_color(object, hit, s);
  return s;
}

LitPoint lit_point(const ShadeContext& context, const SceneHit& hit, const glm::dvec3& direction,
                   ShadingPoint& surface, ShadeStats& stats, const RayCone& cone) {
  LitPoint point;
  lit_point(context, hit, direction, surface, stats, cone, point);
  return point;
}

void lit_point(const ShadeContext& context, const SceneHit& hit, const glm::dvec3& direction,
               ShadingPoint& surface, ShadeStats& stats, const RayCone& cone, LitPoint& point) {
  const Scene& scene = context.scene;
  if (surface.singular) ++stats.singular_normals;
  // The side the viewer sees: for implicits f < 0 is the inside, seen when the ray runs along
  // ∇f; for meshes the back of the counter-clockwise front face.
  glm::dvec3 ng = surface.geometric_normal;
  const bool inside = glm::dot(ng, direction) > 0;
  if (inside) ng = -ng;
  glm::dvec3 n = surface.shading_normal;
  if (glm::dot(n, ng) < 0) n = -n;
  const int material = inside ? surface.back_material : surface.front_material;
  const Material& m = scene.materials[material];
  point.material = &m;
  point.diffuse = m.diffuse;
  point.ambient = m.ambient;
  // A mesh's colours and a texture each multiply the diffuse colour; an ambient the material
  // does not set follows the product.
  bool tinted = false;
  if (surface.has_color) {
    point.diffuse *= surface.color;
    tinted = true;
  }
  if (m.diffuse_texture && context.textures) {
    if (hit.kind == SceneHit::Kind::mesh) mesh_texture_fields(scene, hit, surface);
    const SurfaceFootprint footprint = surface_footprint_at(
        scene, hit, direction, surface, hit.root.t, cone);  // t: distance (unit direction)
    const glm::dvec3 texel = texture_color(*context.textures, context.material_texture[material],
                                           *m.diffuse_texture, surface, footprint);
    point.diffuse *= texel;
    tinted = true;
  }
  if (tinted && m.ambient_follows_texture) point.ambient = ambient_per_diffuse * point.diffuse;

  const glm::dvec3 p = surface.position;
  // Spawned rays leave along the geometric normal, by the hit's error bound: an interpolated
  // normal can point into the surface.
  // Embree rounds the spawned origin to float in its frame (centred on the camera), so the
  // rounding to step over is that of p − frame origin.
  point.spawn = p + offset_distance(p - context.frame_origin, ng, surface.position_error) * ng;
  point.view = -direction;
  point.n = n;
  point.ng = ng;
  point.depth = hit.root.t;
  point.color = point.ambient;
  point.display = context.display;
}

bool light_ray(const Light& light, const LitPoint& point, LightRay& ray) {
  if (light.directional) {
    ray.to_light = -light.direction;
    ray.distance = std::numeric_limits<double>::infinity();
  } else {
    ray.to_light = light.position - point.spawn;
    ray.distance = glm::length(ray.to_light);
    ray.to_light /= ray.distance;
  }
  ray.n_dot_l = glm::dot(point.n, ray.to_light);
  // Written as the skip test so that a NaN casts its ray as before.
  return !(ray.n_dot_l <= 0 || glm::dot(point.ng, ray.to_light) <= 0);
}

const PolynomialSource* const* light_sources(const ShadeContext& context, size_t light) {
  return context.shadows ? context.shadows->sources(light, context.light_spans) : nullptr;
}

void add_light(const ShadeContext& context, const Light& light, const LightRay& ray,
               LitPoint& point, ShadeStats& stats) {
  const Material& m = *point.material;
  // Lambert–Beer: volumes on the way to the light let e^(−∫μ ds) of it through (a shadow too:
  // not for a light that casts none).
  glm::dvec3 radiance = light.radiance;
  if (context.volumes && light.shadows)
    radiance *= context.volumes->transmittance(point.spawn, ray.to_light, 0, ray.distance, stats.volume);
  point.color += radiance * light_term(*m.model, point.diffuse, m.specular, m.shininess, point.n,
                                       ray.to_light, point.view, ray.n_dot_l);
}

void shaded_sample(const LitPoint& point, ShadedSample& sample) {
  // In display values a sample is clamped to 1 before the pixel averages it, as SURFER's
  // Shader.shade does (Color3f.clampMax(1)).
  sample.color = point.display ? glm::min(point.color, glm::dvec3(1)) : point.color;
  sample.normal = point.n;
  sample.depth = point.depth;
  sample.reflect = point.material->reflect;
  sample.spawn_origin = point.spawn;
}

ShadedSample shaded_sample(const LitPoint& point) {
  ShadedSample sample;
  shaded_sample(point, sample);
  return sample;
}

// Flattened: the stages inline into one function, as shade() was before it was staged (out of
// line they cost the kummer bench 2–3 % of its CPU time).
[[gnu::flatten]] ShadedSample shade(const ShadeContext& context, const SceneHit& hit,
                                    const glm::dvec3& direction, ObjectStats& eval,
                                    ShadeStats& stats, const RayCone& cone) {
  const Scene& scene = context.scene;
  ShadingPoint surface;
  if (hit.kind == SceneHit::Kind::mesh) {
    surface = mesh_point(scene, hit, context.frame_origin);
  } else {
    const ImplicitObject& object = *scene.objects[hit.object];
    surface = implicit_point(object, object.surface_at(hit.origin, hit.direction, hit.root,
                                                       eval[hit.object]));
  }
  LitPoint point = lit_point(context, hit, direction, surface, stats, cone);
  for (size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& light = scene.lights[i];
    LightRay ray;
    if (!light_ray(light, point, ray)) continue;
    if (light.shadows) {
      ++stats.shadow_rays;
      if (context.accel.occluded(point.spawn, ray.to_light, 0, ray.distance, eval,
                                 light_sources(context, i)))
        continue;
    }
    add_light(context, light, ray, point, stats);
  }
  return shaded_sample(point);
}

}  // namespace zs
