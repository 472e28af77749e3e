// geom/placement: world → object coordinates for the per-hit path (local_query, surface_at),
// with a shortcut for the identity transform that returns the bits the dmat4 product returns.
#pragma once

#include <cmath>
#include <cstring>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace zs {

/// object_from_world applied to points and directions. When the matrix is the identity (bit for
/// bit) a finite input skips the 16 multiplications: glm computes (m0·x + m1·y) + (m2·z + m3·w)
/// per row, which for the identity and finite x, y, z is x + 0 exactly (the zeros only turn a
/// −0 coordinate into +0, as x + 0.0 does). An inf or NaN coordinate takes the full product, so
/// 0·inf = NaN spreads to the other coordinates as before.
class Placement {
 public:
  explicit Placement(const glm::dmat4& object_from_world)
      : m_(object_from_world), identity_(bits_equal(object_from_world, glm::dmat4(1.0))) {}

  /// object_from_world · (p, 1).
  glm::dvec3 point(const glm::dvec3& p) const {
    if (identity_ && finite(p)) return p + 0.0;
    return glm::dvec3(m_ * glm::dvec4(p, 1.0));
  }
  /// object_from_world · (v, 0).
  glm::dvec3 vector(const glm::dvec3& v) const {
    if (identity_ && finite(v)) return v + 0.0;
    return glm::dvec3(m_ * glm::dvec4(v, 0.0));
  }

  bool identity() const { return identity_; }
  const glm::dmat4& matrix() const { return m_; }

 private:
  static bool bits_equal(const glm::dmat4& a, const glm::dmat4& b) {
    return std::memcmp(&a, &b, sizeof a) == 0;  // −0 entries are no identity: they sign zeros
  }
  static bool finite(const glm::dvec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
  }

  glm::dmat4 m_;
  bool identity_;
};

}  // namespace zs
