#include "accel/embree_scene.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <string>
#include <unordered_map>

#include <pmmintrin.h>
#include <xmmintrin.h>

#include "accel/object_list.h"
#include "accel/user_geometry.h"
#include "core/error.h"

namespace zs {

struct EmbreeScene::Impl {
  /// A few implicit objects, traced outside Embree (accel/object_list); null when they are
  /// Embree user geometry. Embree then holds only the meshes, and no scene at all without any.
  std::unique_ptr<ObjectList> implicits;
  size_t object_count = 0;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<RTCScene> mesh_scenes;         ///< one per distinct mesh, instanced into `scene`
  std::vector<ImplicitGeometry> geometries;  ///< Embree's user data; never reallocated after build
  std::unordered_map<unsigned, int> object_of_geometry;
  std::unordered_map<unsigned, int> mesh_of_instance;
  glm::dvec3 frame_origin{0};
  double device_seconds = 0;
  /// Whether occluded_packet may flag its packets coherent (faster on triangles, bench/HISTORY.md):
  /// with no implicit object in the Embree scene, whose work the coherent traversal would change.
  bool coherent_occlusion = false;
  bool wide = true;  ///< packets search the implicit objects together where they can
};

namespace {

void report_embree_error(void*, RTCError code, const char* message) {
  // Errors from callbacks cannot throw through Embree's C frames; the ones that matter
  // (out of memory at build time) are re-checked after rtcCommitScene.
  (void)code;
  (void)message;
}

/// Fills `ray` in place. Building an RTCRay on the stack and assigning it into an RTCRayHit
/// costs a store-forwarding stall per ray (16-byte loads over the 4-byte stores just made):
/// that was 3 % of a bunny render's samples.
void fill_ray(RTCRay& ray, const glm::dvec3& o, const glm::dvec3& d, double t_min, double t_max) {
  ray.org_x = static_cast<float>(o.x);
  ray.org_y = static_cast<float>(o.y);
  ray.org_z = static_cast<float>(o.z);
  ray.dir_x = static_cast<float>(d.x);
  ray.dir_y = static_cast<float>(d.y);
  ray.dir_z = static_cast<float>(d.z);
  ray.tnear = static_cast<float>(t_min);
  ray.tfar = float_range_end(t_max);
  ray.mask = 0xFFFFFFFFu;
  ray.flags = 0;
  ray.time = 0;
}

RTCRay make_ray(const glm::dvec3& o, const glm::dvec3& d, double t_min, double t_max) {
  RTCRay ray{};
  fill_ray(ray, o, d, t_min, t_max);
  return ray;
}

/// A committed scene holding one triangle geometry over `mesh`'s arrays (shared, not copied).
RTCScene build_triangles(RTCDevice device, const TriangleMesh& mesh) {
  RTCScene scene = rtcNewScene(device);
  // Watertight: without ROBUST a ray exactly along a shared edge (a grid line seen edge-on by a
  // column of pixels) slips between the two triangles (stress case mesh-degenerate-nan).
  rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  // Embree may read 16 bytes at the last vertex; glm::vec3 arrays end at 12, so copy the
  // positions into a padded buffer Embree owns.
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertex_count()));
  for (size_t i = 0; i < mesh.vertex_count(); ++i) {
    vertices[3 * i] = mesh.positions[i].x;
    vertices[3 * i + 1] = mesh.positions[i].y;
    vertices[3 * i + 2] = mesh.positions[i].z;
  }
  rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, mesh.indices.data(), 0,
                             3 * sizeof(uint32_t), mesh.triangle_count());
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(scene);
  return scene;
}

}  // namespace

void set_embree_thread_state() {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

EmbreeScene::EmbreeScene(const std::vector<const ImplicitObject*>& objects,
                         const std::vector<MeshInstance>& meshes,
                         const glm::dvec3& frame_origin, Traversal traversal,
                         const std::string& device_config, bool wide)
    : impl_(std::make_unique<Impl>()) {
  impl_->frame_origin = frame_origin;
  impl_->wide = wide;
  impl_->object_count = objects.size();
  // Pay only for what the scene uses: a few implicit objects need no BVH, and a user-geometry
  // callback per ray and box is pure cost (bench/README.md); without meshes, so are Embree's
  // device start and build.
  if (traversal == Traversal::automatic && !objects.empty() &&
      objects.size() <= ObjectList::max_objects) {
    impl_->implicits = std::make_unique<ObjectList>(objects);
    if (meshes.empty()) return;
  }
  // An Embree configuration, e.g. "isa=avx2" to pin the kernels for benchmark figures compared
  // over time (Embree 3 reads no configuration of its own).
  const auto device_start = std::chrono::steady_clock::now();
  impl_->device = rtcNewDevice(device_config.empty() ? nullptr : device_config.c_str());
  impl_->device_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - device_start).count();
  if (!impl_->device)
    throw Error({}, "cannot create the Embree device: " +
                        std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))),
                ErrorKind::runtime);
  rtcSetDeviceErrorFunction(impl_->device, report_embree_error, nullptr);
  impl_->scene = rtcNewScene(impl_->device);
  // Implicit hits are found in double and checked against the float ray range by our own
  // callbacks; ROBUST keeps Embree's traversal from culling boxes we graze.
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  impl_->geometries.reserve(objects.size());
  for (size_t i = 0; !impl_->implicits && i < objects.size(); ++i) {
    impl_->geometries.push_back({objects[i], static_cast<int>(i), frame_origin});
    const unsigned id = attach_implicit(impl_->device, impl_->scene, impl_->geometries.back());
    impl_->object_of_geometry[id] = static_cast<int>(i);
  }
  // Meshes: a triangle scene per distinct mesh, then an instance per placement.
  std::unordered_map<const TriangleMesh*, RTCScene> prototypes;
  for (size_t i = 0; i < meshes.size(); ++i) {
    RTCScene& prototype = prototypes[meshes[i].mesh];
    if (!prototype) {
      prototype = build_triangles(impl_->device, *meshes[i].mesh);
      impl_->mesh_scenes.push_back(prototype);
    }
    RTCGeometry instance = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(instance, prototype);
    // The placement relative to the frame origin, composed in double before rounding to float.
    glm::dmat4 placed = meshes[i].world_from_object;
    placed[3] -= glm::dvec4(frame_origin, 0.0);
    float m[12];  // 3×4, column-major
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 3; ++r) m[c * 3 + r] = static_cast<float>(placed[c][r]);
    rtcSetGeometryTransform(instance, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, m);
    rtcCommitGeometry(instance);
    const unsigned id = rtcAttachGeometry(impl_->scene, instance);
    rtcReleaseGeometry(instance);
    impl_->mesh_of_instance[id] = static_cast<int>(i);
  }
  rtcCommitScene(impl_->scene);
  impl_->coherent_occlusion = impl_->geometries.empty();
  const RTCError error = rtcGetDeviceError(impl_->device);
  if (error != RTC_ERROR_NONE)
    throw Error({}, "Embree failed to build the scene (error " +
                        std::to_string(static_cast<int>(error)) + ")",
                ErrorKind::runtime);
}

size_t EmbreeScene::object_count() const { return impl_->object_count; }
bool EmbreeScene::uses_embree() const { return impl_->scene != nullptr; }
bool EmbreeScene::implicits_in_embree() const { return !impl_->implicits && impl_->object_count > 0; }
size_t EmbreeScene::mesh_prototype_count() const { return impl_->mesh_scenes.size(); }
double EmbreeScene::device_seconds() const { return impl_->device_seconds; }
const glm::dvec3& EmbreeScene::frame_origin() const { return impl_->frame_origin; }

EmbreeScene::~EmbreeScene() {
  if (impl_->scene) rtcReleaseScene(impl_->scene);
  for (RTCScene s : impl_->mesh_scenes) rtcReleaseScene(s);
  if (impl_->device) rtcReleaseDevice(impl_->device);
}

std::optional<SceneHit> EmbreeScene::intersect(const glm::dvec3& o, const glm::dvec3& d,
                                               double t_min, double t_max,
                                               ObjectStats& object_stats,
                                               double spread,
                                               const PolynomialSource* const* sources) const {
  // One named result on every path, so it is built in the caller's slot, not copied there (the
  // copy stalled like the ray did).
  std::optional<SceneHit> result;
  if (impl_->scene) intersect_embree(o, d, t_min, t_max, object_stats, spread, sources, result);
  if (impl_->implicits)
    intersect_implicits(o, d, t_min, t_max, object_stats.data(), spread, sources, result);
  return result;
}

void EmbreeScene::intersect_implicits(const glm::dvec3& o, const glm::dvec3& d, double t_min,
                                      double t_max, EvalStats* object_stats, double spread,
                                      const PolynomialSource* const* sources,
                                      std::optional<SceneHit>& result) const {
  // Over what the meshes left of the ray: the nearer hit wins.
  int object = -1;
  const auto root = impl_->implicits->intersect(o, d, t_min, result ? result->root.t : t_max,
                                                object_stats, spread, sources, object);
  if (!root) return;
  SceneHit& hit = result.emplace();
  hit.object = object;
  hit.root = *root;
  hit.origin = o;  // the objects were searched on the double ray
  hit.direction = d;
}

bool EmbreeScene::intersect_implicits_wide(const PacketRay* rays, int count, double t_min,
                                           double t_max, ObjectStats& object_stats, double spread,
                                           std::optional<SceneHit>* hits,
                                           ObjectStats* lane_stats) const {
  if (!impl_->implicits->wide()) return false;
  // The rays by coordinate, as the object clips them (lanes [0, count) only: no zeroing).
  ImplicitObject::HitRays wide;
  for (int i = 0; i < count; ++i) {
    ObjectList::set_wide_ray(wide, i, rays[i].origin, rays[i].direction, t_min,
                             hits[i] ? hits[i]->root.t : t_max);
    wide.stats[i] = (lane_stats ? lane_stats[i] : object_stats).data();
    wide.source[i] = rays[i].sources ? rays[i].sources[0] : nullptr;
  }
  std::optional<Root> roots[max_packet_width];
  impl_->implicits->intersect_wide(wide, count, spread, roots);
  for (int i = 0; i < count; ++i) {
    if (!roots[i]) continue;
    SceneHit& hit = hits[i].emplace();
    hit.object = 0;
    hit.root = *roots[i];
    hit.origin = rays[i].origin;
    hit.direction = rays[i].direction;
  }
  return true;
}

void EmbreeScene::intersect_embree(const glm::dvec3& o, const glm::dvec3& d, double t_min,
                                   double t_max, ObjectStats& object_stats, double spread,
                                   const PolynomialSource* const* sources,
                                   std::optional<SceneHit>& result) const {
  RayContext context;
  rtcInitIntersectContext(&context.embree);
  context.object_stats = object_stats.data();
  context.spread = spread;
  context.origin = &o;
  context.direction = &d;
  context.sources = sources;
  RTCRayHit rayhit{};
  fill_ray(rayhit.ray, o - impl_->frame_origin, d, t_min, t_max);
  rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context.embree, &rayhit);
  if (rayhit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return;
  SceneHit& hit = result.emplace();
  if (rayhit.hit.instID[0] != RTC_INVALID_GEOMETRY_ID) {
    hit.kind = SceneHit::Kind::mesh;
    hit.object = impl_->mesh_of_instance.at(rayhit.hit.instID[0]);
    hit.root = Root{rayhit.ray.tfar, 0};
    hit.triangle = rayhit.hit.primID;
    hit.u = rayhit.hit.u;
    hit.v = rayhit.hit.v;
  } else {
    hit.object = impl_->object_of_geometry.at(rayhit.hit.geomID);
    // Every accepted hit lowers tfar, so the last root our callback stored is the closest one.
    hit.root = context.root;
    hit.origin = o;  // the callbacks intersected the double ray
    hit.direction = d;
    return;
  }
  hit.origin = glm::dvec3(rayhit.ray.org_x, rayhit.ray.org_y, rayhit.ray.org_z) + impl_->frame_origin;
  hit.direction = {rayhit.ray.dir_x, rayhit.ray.dir_y, rayhit.ray.dir_z};
}

namespace {

void trace_packet(const int* valid, RTCScene scene, RTCIntersectContext* context, RTCRayHit4& rh) {
  rtcIntersect4(valid, scene, context, &rh);
}
void trace_packet(const int* valid, RTCScene scene, RTCIntersectContext* context, RTCRayHit8& rh) {
  rtcIntersect8(valid, scene, context, &rh);
}

void occlude_packet(const int* valid, RTCScene scene, RTCIntersectContext* context, RTCRay4& r) {
  rtcOccluded4(valid, scene, context, &r);
}
void occlude_packet(const int* valid, RTCScene scene, RTCIntersectContext* context, RTCRay8& r) {
  rtcOccluded8(valid, scene, context, &r);
}

/// Fills lane i of a packet (RTCRay4 or RTCRay8) as fill_ray fills a single ray, `o` already in
/// Embree's frame; the ray id names the lane for the callbacks (RayContext::lanes).
template <class RayK>
void fill_lane(RayK& ray, int i, const glm::dvec3& o, const glm::dvec3& d, double t_min,
               double t_max) {
  ray.org_x[i] = static_cast<float>(o.x);
  ray.org_y[i] = static_cast<float>(o.y);
  ray.org_z[i] = static_cast<float>(o.z);
  ray.dir_x[i] = static_cast<float>(d.x);
  ray.dir_y[i] = static_cast<float>(d.y);
  ray.dir_z[i] = static_cast<float>(d.z);
  ray.tnear[i] = static_cast<float>(t_min);
  ray.tfar[i] = float_range_end(t_max);
  ray.mask[i] = 0xFFFFFFFFu;
  ray.id[i] = static_cast<unsigned>(i);
  ray.flags[i] = 0;
  ray.time[i] = 0;
}

/// intersect_packet for one packet type (RTCRayHit4 or RTCRayHit8): fill the lanes, trace, and
/// read each lane's hit as intersect() reads a single one.
template <class RayHitK, int K>
void intersect_lanes(const EmbreeScene::Impl& impl, const PacketRay* rays, int count,
                     double t_min, double t_max, RayContext& context,
                     std::optional<SceneHit>* hits) {
  RayHitK rh;
  alignas(64) int valid[K];
  for (int i = 0; i < K; ++i) {
    const bool on = i < count;
    valid[i] = on ? -1 : 0;
    fill_lane(rh.ray, i, on ? rays[i].origin - impl.frame_origin : glm::dvec3(0),
              on ? rays[i].direction : glm::dvec3(0, 0, 1), t_min, t_max);
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  trace_packet(valid, impl.scene, &context.embree, rh);
  for (int i = 0; i < count; ++i) {
    hits[i].reset();
    if (rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
    SceneHit& hit = hits[i].emplace();
    if (rh.hit.instID[0][i] != RTC_INVALID_GEOMETRY_ID) {
      hit.kind = SceneHit::Kind::mesh;
      hit.object = impl.mesh_of_instance.at(rh.hit.instID[0][i]);
      hit.root = Root{rh.ray.tfar[i], 0};
      hit.triangle = rh.hit.primID[i];
      hit.u = rh.hit.u[i];
      hit.v = rh.hit.v[i];
      hit.origin = glm::dvec3(rh.ray.org_x[i], rh.ray.org_y[i], rh.ray.org_z[i]) + impl.frame_origin;
      hit.direction = {rh.ray.dir_x[i], rh.ray.dir_y[i], rh.ray.dir_z[i]};
    } else {
      hit.object = impl.object_of_geometry.at(rh.hit.geomID[i]);
      hit.root = context.lanes[i].root;  // the lane's last accepted root is its closest
      hit.origin = rays[i].origin;
      hit.direction = rays[i].direction;
    }
  }
}

/// occluded_packet for one packet type (RTCRay4 or RTCRay8): fill the lanes, trace, and read
/// each lane as occluded() reads a single ray.
template <class RayK, int K>
void occluded_lanes(const EmbreeScene::Impl& impl, const OcclusionRay* rays, int count,
                    RayContext& context, bool* blocked) {
  RayK ray;
  alignas(64) int valid[K];
  for (int i = 0; i < K; ++i) {
    const bool on = i < count;
    valid[i] = on ? -1 : 0;
    fill_lane(ray, i, on ? rays[i].origin - impl.frame_origin : glm::dvec3(0),
              on ? rays[i].direction : glm::dvec3(0, 0, 1), on ? rays[i].t_min : 0,
              on ? rays[i].t_max : 0);
  }
  occlude_packet(valid, impl.scene, &context.embree, ray);
  for (int i = 0; i < count; ++i) blocked[i] = ray.tfar[i] < 0;
}

/// The callbacks' view of a packet's rays (RayContext::lanes); the lanes' own counters are the
/// caller's to set.
template <class Ray>
void packet_lanes(const Ray* rays, int count, PacketLane* lanes) {
  for (int i = 0; i < count; ++i) {
    lanes[i].origin = &rays[i].origin;
    lanes[i].direction = &rays[i].direction;
    lanes[i].sources = rays[i].sources;
  }
}

void check_packet(const char* what, int count, int width) {
  if (!(width == 4 || width == 8) || count < 1 || count > width)
    throw Error({}, std::string(what) + ": " + std::to_string(count) + " rays in a packet of " +
                        std::to_string(width), ErrorKind::runtime);
}

}  // namespace

void EmbreeScene::occluded_packet(const OcclusionRay* rays, int count, int width,
                                  ObjectStats& object_stats, bool* blocked) const {
  check_packet("occluded_packet", count, width);
  if (impl_->scene)
    occluded_packet_embree(rays, count, width, object_stats, blocked);
  else
    std::fill(blocked, blocked + count, false);
  // The implicit objects outside Embree where no mesh blocks the ray already: each lane does
  // what occluded() does for its ray, the lanes together where the object can.
  if (!impl_->implicits) return;
  if (impl_->wide && impl_->implicits->wide()) {
    // The rays no mesh blocked, by coordinate (lanes [0, n) only: no zeroing per packet).
    ImplicitObject::HitRays wide;
    int lane[max_packet_width];
    int n = 0;
    for (int i = 0; i < count; ++i) {
      if (blocked[i]) continue;
      const OcclusionRay& r = rays[i];
      ObjectList::set_wide_ray(wide, n, r.origin, r.direction, r.t_min, r.t_max);
      wide.stats[n] = r.object_stats ? r.object_stats : object_stats.data();
      wide.source[n] = r.sources ? r.sources[0] : nullptr;
      lane[n++] = i;
    }
    if (n == 0) return;
    bool wide_blocked[max_packet_width];
    impl_->implicits->occluded_wide(wide, n, wide_blocked);
    for (int k = 0; k < n; ++k) blocked[lane[k]] = wide_blocked[k];
    return;
  }
  for (int i = 0; i < count; ++i) {
    const OcclusionRay& r = rays[i];
    if (!blocked[i])
      blocked[i] = impl_->implicits->occluded(r.origin, r.direction, r.t_min, r.t_max,
                                              r.object_stats ? r.object_stats : object_stats.data(),
                                              r.sources);
  }
}

void EmbreeScene::occluded_packet_embree(const OcclusionRay* rays, int count, int width,
                                         ObjectStats& object_stats, bool* blocked) const {
  PacketLane lanes[max_packet_width];
  packet_lanes(rays, count, lanes);
  for (int i = 0; i < count; ++i) lanes[i].object_stats = rays[i].object_stats;
  RayContext context;
  rtcInitIntersectContext(&context.embree);
  // Embree's coherent packet traversal visits boxes in another order than rtcOccluded1 does
  // (and an occlusion query stops at the first blocker), and calls an implicit object back for
  // lanes whose own ray misses its box: a lane's work would then differ from the single ray's
  // (tests/render/packet_test). So coherent only without implicit objects.
  if (impl_->coherent_occlusion) context.embree.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  context.object_stats = object_stats.data();
  context.lanes = lanes;
  if (width == 4)
    occluded_lanes<RTCRay4, 4>(*impl_, rays, count, context, blocked);
  else
    occluded_lanes<RTCRay8, 8>(*impl_, rays, count, context, blocked);
}

void EmbreeScene::intersect_packet(const PacketRay* rays, int count, int width, double t_min,
                                   double t_max, ObjectStats& object_stats, double spread,
                                   std::optional<SceneHit>* hits, ObjectStats* lane_stats) const {
  check_packet("intersect_packet", count, width);
  if (impl_->scene)
    intersect_packet_embree(rays, count, width, t_min, t_max, object_stats, spread, hits,
                            lane_stats);
  else
    for (int i = 0; i < count; ++i) hits[i].reset();
  // The implicit objects outside Embree over what the meshes left of each ray: together where
  // the object's strategy has a wide path, else lane by lane.
  if (!impl_->implicits) return;
  if (impl_->wide && intersect_implicits_wide(rays, count, t_min, t_max, object_stats, spread,
                                              hits, lane_stats))
    return;
  for (int i = 0; i < count; ++i)
    intersect_implicits(rays[i].origin, rays[i].direction, t_min, t_max,
                        (lane_stats ? lane_stats[i] : object_stats).data(), spread,
                        rays[i].sources, hits[i]);
}

void EmbreeScene::intersect_packet_embree(const PacketRay* rays, int count, int width,
                                          double t_min, double t_max, ObjectStats& object_stats,
                                          double spread, std::optional<SceneHit>* hits,
                                          ObjectStats* lane_stats) const {
  PacketLane lanes[max_packet_width];
  packet_lanes(rays, count, lanes);
  for (int i = 0; i < count; ++i) lanes[i].object_stats = lane_stats ? lane_stats[i].data() : nullptr;
  RayContext context;
  rtcInitIntersectContext(&context.embree);
  // Camera rays of neighbouring pixels: Embree may trace them as one packet throughout.
  context.embree.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  context.object_stats = object_stats.data();
  context.spread = spread;
  context.lanes = lanes;
  if (width == 4)
    intersect_lanes<RTCRayHit4, 4>(*impl_, rays, count, t_min, t_max, context, hits);
  else
    intersect_lanes<RTCRayHit8, 8>(*impl_, rays, count, t_min, t_max, context, hits);
}

bool EmbreeScene::native_packets(int width) const {
  if (!impl_->device) return false;
  const RTCDeviceProperty property = width == 4   ? RTC_DEVICE_PROPERTY_NATIVE_RAY4_SUPPORTED
                                     : width == 8 ? RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED
                                                  : RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED;
  return rtcGetDeviceProperty(impl_->device, property) != 0;
}

bool EmbreeScene::occluded(const glm::dvec3& o, const glm::dvec3& d, double t_min,
                           double t_max, ObjectStats& object_stats,
                           const PolynomialSource* const* sources) const {
  // Meshes first (cheap), then the implicit objects outside Embree.
  if (impl_->scene && occluded_embree(o, d, t_min, t_max, object_stats, sources)) return true;
  return impl_->implicits &&
         impl_->implicits->occluded(o, d, t_min, t_max, object_stats.data(), sources);
}

bool EmbreeScene::occluded_embree(const glm::dvec3& o, const glm::dvec3& d, double t_min,
                                  double t_max, ObjectStats& object_stats,
                                  const PolynomialSource* const* sources) const {
  RayContext context;
  rtcInitIntersectContext(&context.embree);
  context.object_stats = object_stats.data();
  context.origin = &o;
  context.direction = &d;
  context.sources = sources;
  RTCRay ray = make_ray(o - impl_->frame_origin, d, t_min, t_max);
  rtcOccluded1(impl_->scene, &context.embree, &ray);
  return ray.tfar < 0;
}

}  // namespace zs
