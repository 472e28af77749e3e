#include "render/packet_shade.h"

namespace zs {

bool packet_shading_on(PacketShading mode) { return mode != PacketShading::off; }

PacketShader::PacketShader(const ShadeContext& context, bool count_work)
    : context_(context), count_work_(count_work) {
  if (count_work_)
    for (ObjectStats& s : lane_stats_) s.resize(context.accel.object_count());
}

void PacketShader::surface_points(const CameraPacket& packet, ObjectStats& eval) {
  const Scene& scene = context_.scene;
  const int count = packet.count();
  bool done[max_packet_width] = {};
  for (int lane = 0; lane < count; ++lane) {
    const std::optional<SceneHit>& hit = packet.hit(lane);
    if (!hit || done[lane]) continue;
    if (hit->kind == SceneHit::Kind::mesh) {
      surfaces_[lane] = mesh_point(scene, *hit, context_.frame_origin);
      continue;
    }
    // This lane and the later ones on the same object (all of them at once, or with per-lane
    // counters each alone).
    int group[max_packet_width];
    int n = 0;
    for (int other = lane; other < count; ++other) {
      const std::optional<SceneHit>& h = packet.hit(other);
      if (done[other] || !h || h->kind != SceneHit::Kind::implicit || h->object != hit->object)
        continue;
      group[n++] = other;
      done[other] = true;
      if (count_work_) break;
    }
    glm::dvec3 origins[max_packet_width], directions[max_packet_width];
    Root roots[max_packet_width];
    for (int k = 0; k < n; ++k) {
      const SceneHit& h = *packet.hit(group[k]);
      origins[k] = h.origin;
      directions[k] = h.direction;
      roots[k] = h.root;
    }
    const ImplicitObject& object = *scene.objects[hit->object];
    SurfacePoint points[max_packet_width];
    EvalStats& stats = count_work_ ? lane_stats_[lane][hit->object] : eval[hit->object];
    object.surfaces_at(n, origins, directions, roots, stats, points);
    for (int k = 0; k < n; ++k) implicit_point(object, points[k], surfaces_[group[k]]);
  }
}

void PacketShader::shade(const CameraPacket& packet, ObjectStats& eval, ShadeStats& stats) {
  const Scene& scene = context_.scene;
  const int count = packet.count();
  surface_points(packet, eval);
  // The hit lanes, once: every stage below runs over them alone.
  int hit_lanes[max_packet_width];
  int hits = 0;
  for (int lane = 0; lane < count; ++lane) {
    work_[lane] = {};
    if (packet.hit(lane)) hit_lanes[hits++] = lane;
  }
  for (int h = 0; h < hits; ++h) {
    const int lane = hit_lanes[h];
    lit_point(context_, *packet.hit(lane), packet.ray(lane).direction, surfaces_[lane], stats,
              context_.camera_cone, points_[lane]);
  }
  // Per light, the lanes whose shadow ray it casts go out as one packet; each lane then adds
  // the lights in scene order, as shade() does.
  for (size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& light = scene.lights[i];
    const PolynomialSource* const* sources = light_sources(context_, i);
    OcclusionRay* rays = shadow_rays_.data();
    LightRay* light_rays = light_rays_.data();
    int* lanes = shadow_lanes_.data();
    int n = 0;
    for (int h = 0; h < hits; ++h) {
      const int lane = hit_lanes[h];
      if (!light_ray(light, points_[lane], light_rays[n])) continue;
      if (!light.shadows) {  // nothing can block it: lit as it is, as shade() does
        add_light(context_, light, light_rays[n], points_[lane], stats);
        continue;
      }
      ++stats.shadow_rays;
      OcclusionRay& r = rays[n];
      r.origin = points_[lane].spawn;
      r.direction = light_rays[n].to_light;
      r.t_min = 0;
      r.t_max = light_rays[n].distance;
      r.sources = sources;
      r.object_stats = count_work_ ? lane_stats_[lane].data() : nullptr;
      lanes[n++] = lane;
    }
    if (n == 0) continue;
    bool blocked[max_packet_width];
    ++stats.shadow_packets;
    context_.accel.occluded_packet(rays, n, n <= 4 ? 4 : 8, eval, blocked);
    for (int k = 0; k < n; ++k)
      if (!blocked[k]) add_light(context_, light, light_rays[k], points_[lanes[k]], stats);
  }
  for (int h = 0; h < hits; ++h) {
    const int lane = hit_lanes[h];
    shaded_sample(points_[lane], samples_[lane]);
    if (count_work_) work_[lane] = CameraPacket::move_work(lane_stats_[lane], eval);
  }
}

}  // namespace zs
