// math/trackball: virtual sphere with hyperbolic sheet, axis a × b, arc angle, Rodrigues.
#include "math/trackball.h"

#include <cmath>

#include <glm/geometric.hpp>

#include "math/transform.h"

namespace zs {

glm::dvec3 trackball_point(const glm::dvec2& p, double radius) {
  const double r2 = radius * radius;
  const double d2 = p.x * p.x + p.y * p.y;
  // Holroyd's sheet: at d² = r²/2 both give z = r/√2 and slope −1, so the surface is C¹.
  const double z = d2 <= 0.5 * r2 ? std::sqrt(r2 - d2) : 0.5 * r2 / std::sqrt(d2);
  return {p.x, p.y, z};
}

glm::dmat3 trackball_rotation(const glm::dvec2& a, const glm::dvec2& b, double radius) {
  const glm::dvec3 pa = unit_vector(trackball_point(a, radius));
  const glm::dvec3 pb = unit_vector(trackball_point(b, radius));
  const glm::dvec3 axis = glm::cross(pa, pb);
  const double sine = glm::length(axis), cosine = glm::dot(pa, pb);
  // atan2 keeps the angle accurate for tiny and for nearly opposite arcs, where acos of the dot
  // product loses half the digits.
  const double angle = std::atan2(sine, cosine);
  if (!(sine > 0)) {
    if (cosine > 0) return glm::dmat3(1.0);  // no motion
    // Opposite points: every axis perpendicular to pa turns pa onto pb; take the one in the
    // plane of pa and the coordinate axis least aligned with it.
    const glm::dvec3 e = std::abs(pa.x) < 0.5 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
    return glm::dmat3(rotation(glm::cross(pa, e), 180.0));
  }
  if (angle == 0) return glm::dmat3(1.0);
  return glm::dmat3(rotation(axis, angle * 180.0 / M_PI));
}

}  // namespace zs
