// geom/placement: world → object coordinates for the per-hit path (local_query, surface_at),
// with a shortcut for the identity transform that returns the bits the dmat4 product returns.
#pragma once

#include <bit>
#include <cstdint>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace zs {

/// object_from_world applied to points and directions. When the matrix is the identity in value
/// (glm::inverse of the identity has −0 entries, so not in bits) a point or direction whose
/// coordinates are all finite and non-zero skips the 16 multiplications: glm computes
/// (m0·x + m1·y) + (m2·z + m3·w) per row, and with entries 1 and ±0 that is x + ±0 + ±0, which
/// is x exactly for finite non-zero x. A zero coordinate (whose sign the ±0 terms decide), an inf
/// or a NaN (0·inf = NaN spreads to the other rows) takes the full product, as before.
class Placement {
 public:
  explicit Placement(const glm::dmat4& object_from_world)
      : m_(object_from_world), identity_(object_from_world == glm::dmat4(1.0)) {}

  /// object_from_world · (p, 1).
  glm::dvec3 point(const glm::dvec3& p) const {
    if (identity_ && plain(p)) return p;
    return glm::dvec3(m_ * glm::dvec4(p, 1.0));
  }
  /// object_from_world · (v, 0).
  glm::dvec3 vector(const glm::dvec3& v) const {
    if (identity_ && plain(v)) return v;
    return glm::dvec3(m_ * glm::dvec4(v, 0.0));
  }

  bool identity() const { return identity_; }
  const glm::dmat4& matrix() const { return m_; }

  /// Every coordinate a normal number: |x| in [DBL_MIN, DBL_MAX], by its bits. Zeros, inf and
  /// NaN need the product's ±0 and NaN terms; subnormals too, since render threads run with
  /// denormals-are-zero, under which the product flushes them and the shortcut would not.
  static bool plain(const glm::dvec3& v) {
    return plain(v.x) & plain(v.y) & plain(v.z);
  }
  static bool plain(double x) {
    const uint64_t magnitude = std::bit_cast<uint64_t>(x) & 0x7fff'ffff'ffff'ffffull;
    // Subnormals and 0 wrap around below; inf and NaN are above.
    return magnitude - 0x0010'0000'0000'0000ull < 0x7fe0'0000'0000'0000ull;
  }

 private:
  glm::dmat4 m_;
  bool identity_;
};

}  // namespace zs
