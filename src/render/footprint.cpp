// render/footprint: ray cones and texture-space derivatives. See footprint.h.
#include "render/footprint.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace zs {
namespace {

/// A unit vector perpendicular to unit `d` (Duff et al. 2017's branchless basis, first vector).
glm::dvec3 perpendicular(const glm::dvec3& d) {
  const double sign = std::copysign(1.0, d.z);
  const double a = -1.0 / (sign + d.z);
  const double b = d.x * d.y * a;
  return {1.0 + sign * d.x * d.x * a, sign * b, -sign * d.x};
}

}  // namespace

void surface_footprint(const glm::dvec3& d, const glm::dvec3& n, double width, glm::dvec3& dpdx,
                       glm::dvec3& dpdy) {
  // The cone's cross-section is a disc of diameter `width` across d. Carried along d onto the
  // plane, the diameter across both d and n keeps its length; the one in their plane is
  // stretched by 1/|cos θ| along the ray's projection onto the plane.
  const double cos_theta = glm::dot(d, n);
  glm::dvec3 along = d - cos_theta * n;  // the ray's projection onto the plane
  const double length = glm::length(along);
  along = length > 1e-12 ? along / length : perpendicular(n);
  const glm::dvec3 across = glm::cross(n, along);
  constexpr double min_cos = 1.0 / 64;
  dpdx = along * (width / std::max(std::abs(cos_theta), min_cos));
  dpdy = across * width;
}

void triangle_uv_gradients(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& p2,
                           const glm::dvec2& uv0, const glm::dvec2& uv1, const glm::dvec2& uv2,
                           glm::dvec3& grad_u, glm::dvec3& grad_v) {
  // dp = α e1 + β e2 in the plane, duv = α Δuv1 + β Δuv2; α, β from the Gram system of the edges.
  const glm::dvec3 e1 = p1 - p0, e2 = p2 - p0;
  const glm::dvec2 d1 = uv1 - uv0, d2 = uv2 - uv0;
  const double a = glm::dot(e1, e1), b = glm::dot(e1, e2), c = glm::dot(e2, e2);
  const double det = a * c - b * b;
  if (!(det > 0)) {
    grad_u = grad_v = glm::dvec3(0);
    return;
  }
  // α = ((c e1 − b e2) · dp) / det, β = ((a e2 − b e1) · dp) / det.
  const glm::dvec3 alpha = (c * e1 - b * e2) / det, beta = (a * e2 - b * e1) / det;
  grad_u = d1.x * alpha + d2.x * beta;
  grad_v = d1.y * alpha + d2.y * beta;
}

void spherical_gradients(const glm::dvec3& p, double scale, glm::dvec3& grad_s,
                         glm::dvec3& grad_t) {
  // s = (1/2 + atan2(z, x) / 2π)·scale, t = acos(y / r) / π · scale.
  const double rho2 = p.x * p.x + p.z * p.z, r2 = rho2 + p.y * p.y;
  if (!(rho2 > 0) || !(r2 > 0)) {  // on the axis: the mapping is singular
    grad_s = grad_t = glm::dvec3(0);
    return;
  }
  const double rho = std::sqrt(rho2);
  grad_s = glm::dvec3(-p.z, 0, p.x) * (scale / (2 * M_PI * rho2));
  // d acos(y/r) = −(r² e_y − y p) / (r² ρ): the polar angle grows away from +y.
  grad_t = -(glm::dvec3(0, r2, 0) - p.y * p) * (scale / (M_PI * r2 * rho));
}

void direction_footprint(const glm::dvec3& d, double spread, glm::dvec3& ddx, glm::dvec3& ddy) {
  const glm::dvec3 u = perpendicular(d);
  ddx = u * spread;
  ddy = glm::cross(d, u) * spread;
}

}  // namespace zs
