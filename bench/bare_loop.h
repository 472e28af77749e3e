// bench/bare_loop: what the bare-Embree programs (embree_bare, floor) share — the renderer's tile
// schedule on T threads, the process's CPU time and a median.
#pragma once

#include <algorithm>
#include <limits>
#include <vector>

#include <embree3/rtcore.h>
#include <glm/vec3.hpp>

#include <sys/resource.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "accel/embree_scene.h"
#include "render/camera.h"
#include "scene/scene.h"

namespace zs_bench {

/// The renderer's tiles of `scene`, traced on `threads` threads as the renderer schedules them:
/// trace(x0, y0, x1, y1, context) returns a tile's count (hits or rays), with one Context per
/// task; the sum over tiles is returned (so nothing is optimised away).
template <class Context, class TraceTile>
long over_tiles(const zs::Scene& scene, int threads, TraceTile&& trace) {
  const int w = scene.desc.render.width, h = scene.desc.render.height;
  const int size = scene.desc.render.tile_size;
  const int columns = (w + size - 1) / size, rows = (h + size - 1) / size;
  std::vector<long> counts(static_cast<size_t>(columns) * rows, 0);
  tbb::task_arena arena(threads);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, columns * rows, 1), [&](const tbb::blocked_range<int>& r) {
      zs::set_embree_thread_state();
      Context context{};
      for (int tile = r.begin(); tile != r.end(); ++tile) {
        const int x0 = (tile % columns) * size, y0 = (tile / columns) * size;
        counts[static_cast<size_t>(tile)] =
            trace(x0, y0, std::min(x0 + size, w), std::min(y0 + size, h), context);
      }
    });
  });
  long total = 0;
  for (long n : counts) total += n;
  return total;
}

/// The camera ray `cr` as Embree's single ray in the frame centred on `frame_origin` (the eye,
/// as EmbreeScene uses), t from 0 to +inf, no hit yet.
inline RTCRayHit camera_rayhit(const zs::CameraRay& cr, const glm::dvec3& frame_origin) {
  const glm::dvec3 o = cr.origin - frame_origin;
  RTCRayHit rh{};
  rh.ray.org_x = static_cast<float>(o.x);
  rh.ray.org_y = static_cast<float>(o.y);
  rh.ray.org_z = static_cast<float>(o.z);
  rh.ray.dir_x = static_cast<float>(cr.direction.x);
  rh.ray.dir_y = static_cast<float>(cr.direction.y);
  rh.ray.dir_z = static_cast<float>(cr.direction.z);
  rh.ray.tnear = 0;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.mask = 0xFFFFFFFFu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

/// Lane i of a camera packet as camera_rayhit fills a single ray; the ray id names the lane.
inline void set_camera_lane(RTCRayHit8& rh, int i, const zs::CameraRay& cr, const glm::dvec3& frame_origin) {
  const glm::dvec3 o = cr.origin - frame_origin;
  rh.ray.org_x[i] = static_cast<float>(o.x);
  rh.ray.org_y[i] = static_cast<float>(o.y);
  rh.ray.org_z[i] = static_cast<float>(o.z);
  rh.ray.dir_x[i] = static_cast<float>(cr.direction.x);
  rh.ray.dir_y[i] = static_cast<float>(cr.direction.y);
  rh.ray.dir_z[i] = static_cast<float>(cr.direction.z);
  rh.ray.tnear[i] = 0;
  rh.ray.tfar[i] = std::numeric_limits<float>::infinity();
  rh.ray.mask[i] = 0xFFFFFFFFu;
  rh.ray.id[i] = static_cast<unsigned>(i);
  rh.ray.flags[i] = 0;
  rh.ray.time[i] = 0;
  rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
}

/// User + system CPU time of the process so far, all threads (as RenderStats::cpu_seconds).
inline double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return seconds(u.ru_utime) + seconds(u.ru_stime);
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace zs_bench
