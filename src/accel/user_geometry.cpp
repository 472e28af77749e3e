#include "accel/user_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <embree3/rtcore_ray.h>
#include <glm/geometric.hpp>

#include "accel/object_list.h"

namespace zs {
namespace {

glm::dvec3 ray_origin(RTCRayN* ray, unsigned n, unsigned i) {
  return {RTCRayN_org_x(ray, n, i), RTCRayN_org_y(ray, n, i), RTCRayN_org_z(ray, n, i)};
}

glm::dvec3 ray_direction(RTCRayN* ray, unsigned n, unsigned i) {
  return {RTCRayN_dir_x(ray, n, i), RTCRayN_dir_y(ray, n, i), RTCRayN_dir_z(ray, n, i)};
}

void implicit_bounds(const RTCBoundsFunctionArguments* args) {
  const auto& object = *static_cast<const ImplicitGeometry*>(args->geometryUserPtr)->object;
  const glm::dvec3 frame = static_cast<const ImplicitGeometry*>(args->geometryUserPtr)->frame_origin;
  auto [lo, hi] = object.world_box();
  lo -= frame;
  hi -= frame;
  // The callbacks intersect the double ray, Embree traverses with its float copy, whose points
  // stray from the double ray's by the rounding of its origin and direction to float: about
  // 2⁻²⁴·(|o| + t·|d|), o the origin in this frame — 0 for camera rays, on a surface for shadow
  // rays — and o + t·d in the box. Widen the box by a millionth of its size and by 2⁻²⁰ of its
  // largest coordinate here, so that the float ray does not skip a box the double one grazes:
  // a single ray and a packet's lane (whose occluded callback Embree may call even when that
  // lane's float ray misses the box) then both leave the decision to the double clip.
  const double reach = std::max({std::abs(lo.x), std::abs(lo.y), std::abs(lo.z), std::abs(hi.x),
                                 std::abs(hi.y), std::abs(hi.z)});
  const glm::dvec3 margin(1e-6 * glm::length(hi - lo) + std::ldexp(reach, -20));
  lo -= margin;
  hi += margin;
  // Round outward so the float box still contains the double one.
  RTCBounds* b = args->bounds_o;
  b->lower_x = std::nextafter(static_cast<float>(lo.x), -INFINITY);
  b->lower_y = std::nextafter(static_cast<float>(lo.y), -INFINITY);
  b->lower_z = std::nextafter(static_cast<float>(lo.z), -INFINITY);
  b->upper_x = std::nextafter(static_cast<float>(hi.x), INFINITY);
  b->upper_y = std::nextafter(static_cast<float>(hi.y), INFINITY);
  b->upper_z = std::nextafter(static_cast<float>(hi.z), INFINITY);
}

/// Writes lane i's hit record for an accepted implicit root.
void set_implicit_hit(const RTCIntersectFunctionNArguments* args, RTCHitN* hit, unsigned n,
                      unsigned i) {
  RTCHitN_Ng_x(hit, n, i) = 0;  // the normal is computed once, for the closest hit
  RTCHitN_Ng_y(hit, n, i) = 0;
  RTCHitN_Ng_z(hit, n, i) = 0;
  RTCHitN_u(hit, n, i) = 0;
  RTCHitN_v(hit, n, i) = 0;
  RTCHitN_primID(hit, n, i) = args->primID;
  RTCHitN_geomID(hit, n, i) = args->geomID;
  RTCHitN_instID(hit, n, i, 0) = args->context->instID[0];
}

/// Calls search(origin, direction, stats, source, lane) with what lane i of a callback searches:
/// a packet lane's own double ray, counters and restriction source (RayContext::lanes, found by
/// the Embree ray id; `lane` its PacketLane), or else the single ray's (`lane` null): the
/// caller's double ray, or Embree's float one moved back to world space. Inlined per branch, as
/// the callbacks run once per ray and box.
template <class Search>
[[gnu::always_inline]] inline void with_callback_ray(const RayContext& context,
                                                     const ImplicitGeometry& geometry,
                                                     RTCRayN* ray, unsigned n, unsigned i,
                                                     Search&& search) {
  if (context.lanes) {
    // A packet lane: the same root search as a single ray, on the lane's own double ray.
    PacketLane& lane = context.lanes[RTCRayN_id(ray, n, i)];
    EvalStats& stats = lane.object_stats ? lane.object_stats[geometry.index]
                                         : context.object_stats[geometry.index];
    search(*lane.origin, *lane.direction, stats,
           lane.sources ? lane.sources[geometry.index] : nullptr, &lane);
    return;
  }
  EvalStats& stats = context.object_stats[geometry.index];
  const PolynomialSource* source = context.sources ? context.sources[geometry.index] : nullptr;
  if (context.origin)
    search(*context.origin, *context.direction, stats, source, nullptr);
  else
    search(ray_origin(ray, n, i) + geometry.frame_origin, ray_direction(ray, n, i), stats, source,
           nullptr);
}

void implicit_intersect(const RTCIntersectFunctionNArguments* args) {
  const auto& geometry = *static_cast<const ImplicitGeometry*>(args->geometryUserPtr);
  const ImplicitObject& object = *geometry.object;
  auto* context = reinterpret_cast<RayContext*>(args->context);
  const unsigned n = args->N;
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, n);
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, n);
  for (unsigned i = 0; i < n; ++i) {
    if (args->valid[i] != -1) continue;
    const float tnear = RTCRayN_tnear(ray, n, i);
    float& tfar = RTCRayN_tfar(ray, n, i);
    with_callback_ray(*context, geometry, ray, n, i,
                      [&](const glm::dvec3& o, const glm::dvec3& d, EvalStats& stats,
                          const PolynomialSource* source, PacketLane* lane) {
                        auto root = object.first_hit(o, d, tnear, tfar, stats, context->spread, source);
                        if (!root) return;
                        // Embree keeps t in float: accept only if the rounded t is still inside
                        // (tnear, tfar).
                        const std::optional<float> t = accepted_t(*root, tnear, tfar);
                        if (!t) return;
                        tfar = *t;
                        (lane ? lane->root : context->root) = *root;
                        set_implicit_hit(args, hit, n, i);
                      });
  }
}

void implicit_occluded(const RTCOccludedFunctionNArguments* args) {
  const auto& geometry = *static_cast<const ImplicitGeometry*>(args->geometryUserPtr);
  const ImplicitObject& object = *geometry.object;
  auto* context = reinterpret_cast<RayContext*>(args->context);
  const unsigned n = args->N;
  RTCRayN* ray = args->ray;
  for (unsigned i = 0; i < n; ++i) {
    if (args->valid[i] != -1) continue;
    float& tfar = RTCRayN_tfar(ray, n, i);
    const float tnear = RTCRayN_tnear(ray, n, i);
    with_callback_ray(*context, geometry, ray, n, i,
                      [&](const glm::dvec3& o, const glm::dvec3& d, EvalStats& stats,
                          const PolynomialSource* source, PacketLane*) {
                        if (object.occluded(o, d, tnear, tfar, stats, source))
                          tfar = -std::numeric_limits<float>::infinity();
                      });
  }
}

}  // namespace

unsigned attach_implicit(RTCDevice device, RTCScene scene, const ImplicitGeometry& user) {
  RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(geometry, 1);
  rtcSetGeometryUserData(geometry, const_cast<ImplicitGeometry*>(&user));
  rtcSetGeometryBoundsFunction(geometry, implicit_bounds, nullptr);
  rtcSetGeometryIntersectFunction(geometry, implicit_intersect);
  rtcSetGeometryOccludedFunction(geometry, implicit_occluded);
  rtcCommitGeometry(geometry);
  const unsigned id = rtcAttachGeometry(scene, geometry);
  rtcReleaseGeometry(geometry);
  return id;
}

}  // namespace zs
