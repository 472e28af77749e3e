// geom/bounds: the region of an object's own space where its surface is looked for — a box or a
// sphere — and the clipping of rays against it.
#pragma once

#include <optional>
#include <string>
#include <utility>

#include <glm/vec3.hpp>

namespace zs {

struct ClipRays8;
struct ClipRanges8;

/// An axis-aligned box or an origin-centred sphere, in object coordinates.
struct Bounds {
  enum class Kind { box, sphere };
  Kind kind = Kind::box;
  glm::dvec3 lo{-1}, hi{1};  ///< box corners (also the sphere's enclosing box)
  double radius = 1;         ///< sphere radius

  static Bounds box(const glm::dvec3& lo, const glm::dvec3& hi);
  static Bounds sphere(double radius);

  /// The longest chord: the box diagonal, or the sphere diameter.
  double diagonal() const;

  /// The parameter range [t_in, t_out] ∩ [t_min, t_max] of origin + t·direction inside the bounds,
  /// or nothing when the ray misses them.
  std::optional<std::pair<double, double>> clip(const glm::dvec3& origin,
                                                const glm::dvec3& direction, double t_min,
                                                double t_max) const;

  /// clip for up to max_clip_rays rays at once (geom/bounds_wide): ray l of `in` gets bit l of
  /// out.inside and out.t0[l], out.t1[l] exactly where clip gives it a range, and that range's
  /// bits. Lanes past the caller's rays must hold finite values (any ray will do).
  static constexpr int max_clip_rays = 8;
  void clip_rays(const ClipRays8& in, ClipRanges8& out) const;

  /// Whether p is inside (or on) the bounds.
  bool contains(const glm::dvec3& p) const;

  /// "box [[-2, -2, -2], [2, 2, 2]]" or "sphere 2.5".
  std::string to_string() const;
};

/// The rays of Bounds::clip_rays, by coordinate.
struct ClipRays8 {
  double ox[Bounds::max_clip_rays], oy[Bounds::max_clip_rays], oz[Bounds::max_clip_rays];
  double dx[Bounds::max_clip_rays], dy[Bounds::max_clip_rays], dz[Bounds::max_clip_rays];
  double t_min[Bounds::max_clip_rays], t_max[Bounds::max_clip_rays];
};

/// What Bounds::clip_rays finds: per ray a bit of `inside`, and its range where the bit is set.
struct ClipRanges8 {
  double t0[Bounds::max_clip_rays], t1[Bounds::max_clip_rays];
  unsigned inside = 0;
};

}  // namespace zs
