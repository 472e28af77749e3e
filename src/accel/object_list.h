// accel/object_list: ray queries over a few implicit objects without Embree — each object's
// world box clipped in double, the boxes a ray enters taken nearest first. What a scene without
// meshes is traced with: no device, no build, no callback per ray and box.
#pragma once

#include <limits>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

#include "core/stats.h"
#include "geom/implicit.h"

namespace zs {

/// A ray's t range end as Embree holds it: float, and +inf past float's range. Both traversals
/// accept roots against it, so they agree on what lies inside a ray.
inline float float_range_end(double t) {
  return t >= static_cast<double>(std::numeric_limits<float>::max())
             ? std::numeric_limits<float>::infinity()
             : static_cast<float>(t);
}

/// A root's t as Embree holds a ray's range, in float, when it lies strictly inside (t_near,
/// t_far); nothing otherwise. Both traversals accept a root, and shorten the ray to it, by this.
inline std::optional<float> accepted_t(const Root& root, float t_near, float t_far) {
  const float t = static_cast<float>(root.t);
  if (!(t > t_near && t < t_far)) return std::nullopt;
  return t;
}

/// The implicit objects of a scene (not owned) and their world boxes. Its queries accept a
/// root as Embree's traversal of the same objects does (accel/user_geometry): the ray range in
/// float, a root taken when its float t lies inside it, the range then shortened to it. So a
/// scene gives the same hits whether or not it has meshes, and, with one object, the same
/// image either way.
class ObjectList {
 public:
  /// The most objects a list serves: past this a BVH (Embree's) picks a ray's candidates
  /// faster than trying every box.
  static constexpr size_t max_objects = 16;

  explicit ObjectList(const std::vector<const ImplicitObject*>& objects);

  /// The closest root along o + t·d for t in (t_min, t_max) as EmbreeScene::intersect finds it,
  /// with the object it lies on (`object`, an index into the list); work counted per object.
  std::optional<Root> intersect(const glm::dvec3& o, const glm::dvec3& d, double t_min,
                                double t_max, EvalStats* object_stats, double spread,
                                const PolynomialSource* const* sources, int& object) const;
  /// Whether intersect_wide and occluded_wide serve this list: one object (whose strategy then
  /// searches the rays together, or one by one after clipping them together).
  bool wide() const { return objects_.size() == 1; }
  /// Sets ray i of a wide query: o + t·d for t in (t_min, t_max), the range as Embree holds it
  /// (float), as intersect and occluded take it.
  static void set_wide_ray(ImplicitObject::HitRays& rays, int i, const glm::dvec3& o,
                           const glm::dvec3& d, double t_min, double t_max) {
    rays.set(i, o, d, static_cast<float>(t_min), float_range_end(t_max));
  }
  /// intersect for rays 0 .. count of `rays` at once (count ≤ max_wide_rays; each ray's range
  /// set by set_wide_ray, its counters and source, of object 0, by the caller), where wide():
  /// roots[i] and the work counted in rays.stats[i] are intersect's for ray i, whose hits are
  /// on object 0. The lanes of `rays` from count on are overwritten.
  void intersect_wide(ImplicitObject::HitRays& rays, int count, double spread,
                      std::optional<Root>* roots) const;
  /// occluded for rays 0 .. count at once where wide(), as intersect_wide takes them:
  /// blocked[i] and the work counted in rays.stats[i] are occluded's for ray i.
  void occluded_wide(ImplicitObject::HitRays& rays, int count, bool* blocked) const;
  /// Whether any object blocks o + t·d for t in (t_min, t_max), as EmbreeScene::occluded.
  bool occluded(const glm::dvec3& o, const glm::dvec3& d, double t_min, double t_max,
                EvalStats* object_stats, const PolynomialSource* const* sources) const;

  size_t size() const { return objects_.size(); }

 private:
  /// The objects whose world box o + t·d meets within [t_min, t_max], nearest entry first,
  /// written to `order` (at most size() of them); returns how many.
  int candidates(const glm::dvec3& o, const glm::dvec3& d, double t_min, double t_max,
                 int* order, double* entry) const;

  std::vector<const ImplicitObject*> objects_;
  std::vector<glm::dvec3> lo_, hi_;  ///< world boxes, widened by their rounding margin
};

}  // namespace zs
