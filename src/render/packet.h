// render/packet: camera rays traced as Embree packets — the pixels of a small block at one
// sample offset in one rtcIntersect4/8 — each lane with its own coherent source; shading stays
// per ray (render/integrator). The lanes find the same roots as single rays (accel/user_geometry).
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "accel/embree_scene.h"
#include "render/camera.h"
#include "render/coherent_camera.h"

namespace zs {

/// The pixel block one packet covers: width × height pixels (4 or 8 of them), or off (0 × 0).
struct PacketShape {
  int width = 0;
  int height = 0;
  int lanes() const { return width * height; }
  bool on() const { return lanes() > 0; }
  /// The Embree packet the block is traced as: 4 or 8 lanes.
  int packet_width() const { return lanes() <= 4 ? 4 : 8; }
};

/// `shape` if it is 0 × 0 (off: one rtcIntersect1 per camera ray, for measurements) or W × H
/// with W·H ∈ {2, 4, 8}; anything else is a runtime error (the packet does not hold it).
PacketShape checked_packet_shape(PacketShape shape);

/// The camera rays of one pixel block at one sample offset, traced together. Per lane it keeps
/// the pixel, the ray, its hit and (when asked) the work its intersection cost.
class CameraPacket {
 public:
  /// `coherent` (null: none) must have been made with at least shape.lanes() lanes.
  /// With `count_work`, each lane's implicit work is counted apart (lane_work) before it is
  /// added to the tile's statistics.
  CameraPacket(const EmbreeScene& accel, const Camera& camera, CoherentCamera::Tile* coherent,
               PacketShape shape, bool count_work);

  /// Traces sample (sx, sy) of the block's pixels [x, x + width) × [y, y + height) that lie
  /// before (x_end, y_end), row by row; the work goes into `stats` (one entry per object).
  void trace(int x, int y, int x_end, int y_end, double sx, double sy, ObjectStats& stats);

  int count() const { return count_; }
  int pixel_x(int lane) const { return px_[lane]; }
  int pixel_y(int lane) const { return py_[lane]; }
  CameraRay ray(int lane) const { return {packet_[lane].origin, packet_[lane].direction}; }
  const std::optional<SceneHit>& hit(int lane) const { return hits_[lane]; }

  /// What lane's intersection cost (with count_work): evaluations (point and gradient), and
  /// spans left unresolved and strategy steps, as the film's work planes count them.
  struct Work {
    uint64_t evals = 0;
    uint64_t unresolved = 0;
    uint64_t steps = 0;
  };
  const Work& lane_work(int lane) const { return work_[lane]; }
  /// Moves a lane's counters into `total` (entry by entry) and returns what they sum to.
  static Work move_work(ObjectStats& lane, ObjectStats& total);

 private:
  const EmbreeScene& accel_;
  const Camera& camera_;
  CoherentCamera::Tile* coherent_;
  PacketShape shape_;
  bool count_work_;
  int count_ = 0;
  std::array<int, max_packet_width> px_{}, py_{};
  std::array<PacketRay, max_packet_width> packet_{};
  std::array<std::optional<SceneHit>, max_packet_width> hits_{};
  std::array<ObjectStats, max_packet_width> lane_stats_{};
  std::array<Work, max_packet_width> work_{};
};

}  // namespace zs
