// render/footprint: how much of the scene one camera sample covers, as a ray cone (Akenine-Möller
// et al., "Texture Level of Detail Strategies for Real-Time Ray Tracing", Ray Tracing Gems
// ch. 20), and that cone turned into the texture-space derivatives OpenImageIO's MIP lookups want.
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "render/texture.h"

namespace zs {

/// A ray cone: its width where the ray starts and how fast it grows per unit of distance (the
/// spread angle, small-angle). A primary ray of a perspective camera starts at width 0 with the
/// pixel's angle; an orthographic one keeps the pixel's width. A mirror reflection starts where
/// the cone met the mirror with the same spread (the curvature term is left out: flat mirrors
/// are exact, curved ones keep growing at the incoming rate).
struct RayCone {
  double width = 0;
  double spread = 0;
  double width_at(double distance) const { return width + spread * distance; }
  bool empty() const { return width == 0 && spread == 0; }
};

/// The ellipse a cone of width `width` (unit direction `d`) leaves on a plane with unit normal
/// `n`, as two world vectors: `dpdx` along the ray's projection onto the plane, stretched by
/// 1/|cos θ| (θ between d and n, |cos θ| ≥ 1/64 so that a grazing hit stays finite), and `dpdy`
/// across it, of length `width`.
void surface_footprint(const glm::dvec3& d, const glm::dvec3& n, double width, glm::dvec3& dpdx,
                       glm::dvec3& dpdy);

/// World gradients of a triangle's (u, v) texture coordinates on its plane, from its world
/// corners and their coordinates: duv = (grad_u · dp, grad_v · dp) for dp in the plane.
void triangle_uv_gradients(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& p2,
                           const glm::dvec2& uv0, const glm::dvec2& uv1, const glm::dvec2& uv2,
                           glm::dvec3& grad_u, glm::dvec3& grad_v);

/// Gradients (object space) of the spherical mapping's s and t (render/phong's
/// spherical_coordinates, both times `scale`) at object point p.
void spherical_gradients(const glm::dvec3& p, double scale, glm::dvec3& grad_s, glm::dvec3& grad_t);

/// Two directions spanning a cone of angle `spread` about the unit direction `d`: the
/// directional derivatives an environment lookup wants.
void direction_footprint(const glm::dvec3& d, double spread, glm::dvec3& ddx, glm::dvec3& ddy);

/// The footprint (ds, dt) of two world vectors through the gradients of s and t.
inline TextureFootprint footprint_of(const glm::dvec3& grad_s, const glm::dvec3& grad_t,
                                     const glm::dvec3& dpdx, const glm::dvec3& dpdy) {
  return {grad_s.x * dpdx.x + grad_s.y * dpdx.y + grad_s.z * dpdx.z,
          grad_t.x * dpdx.x + grad_t.y * dpdx.y + grad_t.z * dpdx.z,
          grad_s.x * dpdy.x + grad_s.y * dpdy.y + grad_s.z * dpdy.z,
          grad_t.x * dpdy.x + grad_t.y * dpdy.y + grad_t.z * dpdy.z};
}

}  // namespace zs
