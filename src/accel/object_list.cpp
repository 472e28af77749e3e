#include "accel/object_list.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "core/error.h"
#include "roots/march_wide.h"

namespace zs {
namespace {

/// [t_enter, t_exit] of o + t·d in the box [lo, hi] within [t_min, t_max]; false when empty.
bool slab(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& lo, const glm::dvec3& hi,
          double t_min, double t_max, double& t_enter) {
  double t0 = t_min, t1 = t_max;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0) {
      if (!(o[a] >= lo[a] && o[a] <= hi[a])) return false;
      continue;
    }
    const double inv = 1.0 / d[a];
    double near = (lo[a] - o[a]) * inv, far = (hi[a] - o[a]) * inv;
    if (near > far) std::swap(near, far);
    t0 = std::max(t0, near);
    t1 = std::min(t1, far);
    if (!(t0 <= t1)) return false;  // also false on NaN (an infinite coordinate)
  }
  t_enter = t0;
  return true;
}

}  // namespace

ObjectList::ObjectList(const std::vector<const ImplicitObject*>& objects) : objects_(objects) {
  if (objects_.size() > max_objects)
    throw Error({}, "ObjectList: " + std::to_string(objects_.size()) + " objects, at most " +
                        std::to_string(max_objects), ErrorKind::runtime);
  for (const ImplicitObject* object : objects_) {
    auto [lo, hi] = object->world_box();
    // The box only culls; the object's own clip (ImplicitObject::first_hit) decides. Widen it as
    // accel/user_geometry widens Embree's boxes, so a ray the clip would take is never culled.
    const double reach = std::max({std::abs(lo.x), std::abs(lo.y), std::abs(lo.z), std::abs(hi.x),
                                   std::abs(hi.y), std::abs(hi.z)});
    const glm::dvec3 margin(1e-6 * glm::length(hi - lo) + std::ldexp(reach, -20));
    lo_.push_back(lo - margin);
    hi_.push_back(hi + margin);
  }
}

int ObjectList::candidates(const glm::dvec3& o, const glm::dvec3& d, double t_min, double t_max,
                           int* order, double* entry) const {
  int n = 0;
  for (size_t i = 0; i < objects_.size(); ++i) {
    double t = 0;
    if (!slab(o, d, lo_[i], hi_[i], t_min, t_max, t)) continue;
    // Insertion by entry (a handful of objects), ties in list order: deterministic.
    int k = n++;
    for (; k > 0 && entry[k - 1] > t; --k) {
      entry[k] = entry[k - 1];
      order[k] = order[k - 1];
    }
    entry[k] = t;
    order[k] = static_cast<int>(i);
  }
  return n;
}

std::optional<Root> ObjectList::intersect(const glm::dvec3& o, const glm::dvec3& d, double t_min,
                                          double t_max, EvalStats* object_stats, double spread,
                                          const PolynomialSource* const* sources,
                                          int& object) const {
  const float tnear = static_cast<float>(t_min);
  float tfar = float_range_end(t_max);
  std::optional<Root> closest;
  auto try_object = [&](int i) {
    const ImplicitObject& obj = *objects_[static_cast<size_t>(i)];
    auto root = obj.first_hit(o, d, tnear, tfar, object_stats[i], spread,
                              sources ? sources[i] : nullptr);
    if (!root) return;
    const std::optional<float> t = accepted_t(*root, tnear, tfar);
    if (!t) return;
    tfar = *t;
    closest = root;
    object = i;
  };
  if (objects_.size() == 1) {
    // The object's clip is the only box test a single object needs.
    try_object(0);
    return closest;
  }
  int order[max_objects];
  double entry[max_objects];
  const int n = candidates(o, d, tnear, tfar, order, entry);
  for (int k = 0; k < n && entry[k] <= static_cast<double>(tfar); ++k) try_object(order[k]);
  return closest;
}

void ObjectList::intersect_wide(ImplicitObject::HitRays& rays, int count, double spread,
                                std::optional<Root>* roots) const {
  // intersect's single-object case, ray by ray: the range in float (set_wide_ray), a root
  // inside it taken. The ranges are copied first: the object pads the lanes it is given.
  float tnear[max_wide_rays], tfar[max_wide_rays];
  for (int i = 0; i < count; ++i) {
    tnear[i] = static_cast<float>(rays.rays.t_min[i]);
    tfar[i] = static_cast<float>(rays.rays.t_max[i]);
  }
  objects_[0]->first_hits(rays, count, spread, roots);
  for (int i = 0; i < count; ++i) {
    if (roots[i] && !accepted_t(*roots[i], tnear[i], tfar[i])) roots[i].reset();
  }
}

void ObjectList::occluded_wide(ImplicitObject::HitRays& rays, int count, bool* blocked) const {
  objects_[0]->occluded_many(rays, count, blocked);
}

bool ObjectList::occluded(const glm::dvec3& o, const glm::dvec3& d, double t_min, double t_max,
                          EvalStats* object_stats, const PolynomialSource* const* sources) const {
  const float tnear = static_cast<float>(t_min);
  const float tfar = float_range_end(t_max);
  auto blocks = [&](int i) {
    return objects_[static_cast<size_t>(i)]->occluded(o, d, tnear, tfar, object_stats[i],
                                                      sources ? sources[i] : nullptr);
  };
  if (objects_.size() == 1) return blocks(0);
  int order[max_objects];
  double entry[max_objects];
  const int n = candidates(o, d, tnear, tfar, order, entry);
  for (int k = 0; k < n; ++k)
    if (blocks(order[k])) return true;
  return false;
}

}  // namespace zs
