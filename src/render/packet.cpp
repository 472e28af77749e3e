#include "render/packet.h"

#include <limits>
#include <string>

#include "core/error.h"

namespace zs {

PacketShape checked_packet_shape(PacketShape shape) {
  const int given = shape.width * shape.height;
  if (!(shape.width == 0 && shape.height == 0) &&
      (shape.width < 1 || shape.height < 1 || !(given == 2 || given == 4 || given == 8)))
    throw Error({}, "packet shape " + std::to_string(shape.width) + "x" + std::to_string(shape.height) +
                        ": expected 0x0 (off) or W·H = 2, 4 or 8 pixels",
                ErrorKind::runtime);
  return shape;
}

CameraPacket::CameraPacket(const EmbreeScene& accel, const Camera& camera,
                           CoherentCamera::Tile* coherent, PacketShape shape, bool count_work)
    : accel_(accel), camera_(camera), coherent_(coherent), shape_(shape), count_work_(count_work) {
  if (count_work_)
    for (ObjectStats& s : lane_stats_) s.resize(accel.object_count());
}

void CameraPacket::trace(int x, int y, int x_end, int y_end, double sx, double sy,
                         ObjectStats& stats) {
  count_ = 0;
  double u[max_packet_width], v[max_packet_width];
  for (int j = y; j < y + shape_.height && j < y_end; ++j)
    for (int i = x; i < x + shape_.width && i < x_end; ++i) {
      const int lane = count_++;
      px_[lane] = i;
      py_[lane] = j;
      u[lane] = i + sx;
      v[lane] = j + sy;
    }
  if (count_ == 0) return;
  // The block's rays together (Camera::rays: ray()'s bits, the lanes in vector registers).
  double o[3][max_packet_width], d[3][max_packet_width];
  camera_.rays(u, v, count_, o[0], o[1], o[2], d[0], d[1], d[2]);
  // The lanes' sources together (CoherentCamera::Tile: each row found once).
  const PolynomialSource* const* sources[max_packet_width] = {};
  if (coherent_) coherent_->sources(u, v, count_, sources);
  for (int lane = 0; lane < count_; ++lane) {
    packet_[lane].origin = {o[0][lane], o[1][lane], o[2][lane]};
    packet_[lane].direction = {d[0][lane], d[1][lane], d[2][lane]};
    packet_[lane].sources = sources[lane];
  }
  accel_.intersect_packet(packet_.data(), count_, shape_.packet_width(), 0,
                          std::numeric_limits<double>::infinity(), stats, camera_.pixel_spread(),
                          hits_.data(), count_work_ ? lane_stats_.data() : nullptr);
  if (!count_work_) return;
  for (int lane = 0; lane < count_; ++lane) work_[lane] = move_work(lane_stats_[lane], stats);
}

CameraPacket::Work CameraPacket::move_work(ObjectStats& lane, ObjectStats& total) {
  Work w;
  for (size_t o = 0; o < total.size(); ++o) {
    EvalStats& s = lane[o];
    w.evals += s.evals + s.gradient_evals;
    w.unresolved += s.unresolved;
    w.steps += s.steps;
    total[o] += s;
    s = {};
  }
  return w;
}

}  // namespace zs
