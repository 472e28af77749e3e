// render/packet_shade: a camera packet's hits shaded together — the implicit hits' surface
// points found per object at once (ImplicitObject::surfaces_at), and each light's shadow rays
// traced as one Embree packet (EmbreeScene::occluded_packet) — with shade()'s arithmetic
// (render/phong's stages), so every lane's sample has the bits shade() gives it.
#pragma once

#include <array>

#include "render/packet.h"
#include "render/phong.h"

namespace zs {

/// Whether camera packets' hits are shaded together (PacketShader) or lane by lane (shade()):
/// the same image either way. `automatic`: together, which was measured to pay in every scene
/// once a group's gradients share one vector pass (ImplicitObject::surfaces_at); shadow packets
/// go coherent only without implicit objects (EmbreeScene::occluded_packet; bench/HISTORY.md
/// "Packet shading").
enum class PacketShading { automatic, off, on };

/// Whether camera packets are shaded together under `mode` (off: lane by lane, one
/// rtcOccluded1 per shadow ray).
bool packet_shading_on(PacketShading mode);

/// Shades the hit lanes of camera packets, one packet at a time; made once per tile.
class PacketShader {
 public:
  /// With `count_work`, each lane's work is counted apart (lane_work) before it is added to
  /// the caller's statistics, and surface points are then found lane by lane.
  PacketShader(const ShadeContext& context, bool count_work);

  /// Shades every lane of `packet` that has a hit (sample(lane)); the work goes into `eval`,
  /// the counters into `stats`, as shade() per lane would count them.
  void shade(const CameraPacket& packet, ObjectStats& eval, ShadeStats& stats);

  /// Lane's shaded sample; only for a lane with a hit.
  const ShadedSample& sample(int lane) const { return samples_[lane]; }
  /// What shading lane cost (with count_work), as CameraPacket::lane_work counts it.
  const CameraPacket::Work& lane_work(int lane) const { return work_[lane]; }

 private:
  /// (a) The surface points of the hit lanes: meshes one by one, implicit hits per object.
  void surface_points(const CameraPacket& packet, ObjectStats& eval);

  const ShadeContext& context_;
  bool count_work_;
  std::array<ShadingPoint, max_packet_width> surfaces_{};
  std::array<LitPoint, max_packet_width> points_{};
  std::array<ShadedSample, max_packet_width> samples_{};
  std::array<ObjectStats, max_packet_width> lane_stats_{};
  std::array<CameraPacket::Work, max_packet_width> work_{};
  // One light's shadow rays of the packet: members, so that no packet pays for zeroing them.
  std::array<OcclusionRay, max_packet_width> shadow_rays_{};
  std::array<LightRay, max_packet_width> light_rays_{};
  std::array<int, max_packet_width> shadow_lanes_{};
};

}  // namespace zs
