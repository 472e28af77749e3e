// zs_bench_embree_bare: the triangle-throughput comparison of issue 8. It reads one mesh-only
// scene (default bench/scenes/bunny.toml) and times, alternately in one process:
//
//   bare    a bare Embree scene (one triangle geometry in world coordinates, shifted by the eye
//           like ours, default build flags) and rtcIntersect1 for the same camera rays as
//           zs::Camera makes, over the same 16×16 tiles with tbb::parallel_for on T threads;
//           with --shadows also one rtcOccluded1 per hit towards each light that faces it, as
//           the renderer does. Nothing else: no shading, no film. With --packets the camera
//           rays of 8×1 pixel blocks go in one rtcIntersect8 each (coherent flag), as the
//           renderer's packets do; --packet-shadows also sends a block's shadow rays towards
//           a light in one rtcOccluded8.
//   zeroset zs::render() of the same Scene: camera rays, Phong shading with shadow rays, film
//           (colour only, as for a PNG output). Its camera rays go by packets unless
//           ZS_PACKETS=0 (render/packet).
//
// It prints the median wall time of each (of --repeat runs) and the ratio bare / zeroset, which
// is zeroset's throughput as a fraction of the bare loop's. Embree's ISA follows
// ZS_EMBREE_CONFIG for both (pin isa=avx2 for figures compared over time).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <embree3/rtcore.h>
#include <fmt/format.h>
#include <glm/geometric.hpp>

#include "accel/embree_scene.h"
#include "app/tuning.h"
#include "bare_loop.h"
#include "render/camera.h"
#include "render/integrator.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace {

using zs_bench::median;
using zs_bench::over_tiles;
using zs_bench::process_cpu_seconds;

using clock_type = std::chrono::steady_clock;

struct Bare {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  glm::dvec3 origin{0};  ///< the frame origin: the eye, as EmbreeScene uses
};

/// The scene's meshes with their placements applied, in one triangle geometry each.
Bare build_bare(const zs::Scene& scene, bool robust) {
  Bare b;
  const char* config = std::getenv("ZS_EMBREE_CONFIG");
  b.device = rtcNewDevice(config && *config ? config : nullptr);
  b.scene = rtcNewScene(b.device);
  if (robust) rtcSetSceneFlags(b.scene, RTC_SCENE_FLAG_ROBUST);
  b.origin = scene.desc.camera.eye;
  for (const zs::MeshObject& m : scene.meshes) {
    RTCGeometry g = rtcNewGeometry(b.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0,
                                                          RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                          m.mesh->vertex_count()));
    for (size_t i = 0; i < m.mesh->vertex_count(); ++i) {
      const glm::dvec3 p =
          glm::dvec3(m.world_from_object * glm::dvec4(glm::dvec3(m.mesh->positions[i]), 1.0)) -
          b.origin;
      v[3 * i] = static_cast<float>(p.x);
      v[3 * i + 1] = static_cast<float>(p.y);
      v[3 * i + 2] = static_cast<float>(p.z);
    }
    auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), m.mesh->triangle_count()));
    std::copy(m.mesh->indices.begin(), m.mesh->indices.end(), idx);
    rtcCommitGeometry(g);
    rtcAttachGeometry(b.scene, g);
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(b.scene);
  return b;
}

/// The renderer's shadow ray for a hit: from the hit lifted along the facing normal towards
/// `light`; false when the light is behind the surface.
bool shadow_ray(const Bare& b, const zs::CameraRay& cr, float tfar, glm::dvec3 ng,
                const zs::Light& light, glm::vec3& origin, glm::vec3& direction, float& length) {
  ng = glm::normalize(ng);
  if (glm::dot(ng, cr.direction) > 0) ng = -ng;
  const glm::dvec3 p = cr.origin + static_cast<double>(tfar) * cr.direction + 1e-4 * ng;
  glm::dvec3 l = light.position - p;
  const double distance = glm::length(l);
  l /= distance;
  if (glm::dot(ng, l) <= 0) return false;
  origin = glm::vec3(p - b.origin);
  direction = glm::vec3(l);
  length = static_cast<float>(distance);
  return true;
}

/// One frame of the bare loop; returns the hit count.
long trace_bare(const Bare& b, const zs::Scene& scene, const zs::Camera& camera, int threads,
                bool shadows) {
  return over_tiles<RTCIntersectContext>(scene, threads, [&](int x0, int y0, int x1, int y1, RTCIntersectContext& context) {
        long n = 0;
        for (int y = y0; y < y1; ++y)
          for (int x = x0; x < x1; ++x) {
            const zs::CameraRay cr = camera.ray(x + 0.5, y + 0.5);
            RTCRayHit rh = zs_bench::camera_rayhit(cr, b.origin);
            rtcInitIntersectContext(&context);
            rtcIntersect1(b.scene, &context, &rh);
            if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
            ++n;
            if (!shadows) continue;
            // The renderer's shadow test: to each light in front of the hit.
            for (const zs::Light& light : scene.lights) {
              glm::vec3 from, d;
              float length = 0;
              if (!shadow_ray(b, cr, rh.ray.tfar, {rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z}, light, from,
                              d, length))
                continue;
              RTCRay s{};
              s.org_x = from.x, s.org_y = from.y, s.org_z = from.z;
              s.dir_x = d.x, s.dir_y = d.y, s.dir_z = d.z;
              s.tnear = 0;
              s.tfar = length;
              s.mask = 0xFFFFFFFFu;
              rtcInitIntersectContext(&context);
              rtcOccluded1(b.scene, &context, &s);
            }
          }
        return n;
      });
}

/// trace_bare with the camera rays of 8×1 pixel blocks in one rtcIntersect8 each (coherent
/// flag), as the renderer's packets (render/packet); the shadow rays of a block's hits go one
/// rtcOccluded1 each, or with `packet_shadows` one rtcOccluded8 per block and light.
long trace_bare_packets(const Bare& b, const zs::Scene& scene, const zs::Camera& camera,
                        int threads, bool shadows, bool packet_shadows) {
  return over_tiles<RTCIntersectContext>(scene, threads, [&](int x0, int y0, int x1, int y1, RTCIntersectContext& context) {
        long n = 0;
        for (int y = y0; y < y1; ++y)
          for (int xb = x0; xb < x1; xb += 8) {
            RTCRayHit8 rh;
            alignas(32) int valid[8];
            zs::CameraRay cr[8];
            for (int i = 0; i < 8; ++i) {
              const bool on = xb + i < x1;
              valid[i] = on ? -1 : 0;
              cr[i] = camera.ray(xb + std::min(i, x1 - 1 - xb) + 0.5, y + 0.5);
              zs_bench::set_camera_lane(rh, i, cr[i], b.origin);
            }
            rtcInitIntersectContext(&context);
            context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
            rtcIntersect8(valid, b.scene, &context, &rh);
            for (int i = 0; i < 8; ++i)
              if (valid[i] && rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID) ++n;
            if (!shadows) continue;
            for (const zs::Light& light : scene.lights) {
              RTCRay8 s;
              alignas(32) int lit[8];
              for (int i = 0; i < 8; ++i) {
                glm::vec3 o(0), d(0, 0, 1);
                float length = 0;
                lit[i] = valid[i] && rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID &&
                                 shadow_ray(b, cr[i], rh.ray.tfar[i],
                                            {rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i]},
                                            light, o, d, length)
                             ? -1
                             : 0;
                if (!lit[i]) continue;
                if (!packet_shadows) {
                  RTCRay one{};
                  one.org_x = o.x, one.org_y = o.y, one.org_z = o.z;
                  one.dir_x = d.x, one.dir_y = d.y, one.dir_z = d.z;
                  one.tnear = 0;
                  one.tfar = length;
                  one.mask = 0xFFFFFFFFu;
                  rtcInitIntersectContext(&context);
                  rtcOccluded1(b.scene, &context, &one);
                  continue;
                }
                s.org_x[i] = o.x, s.org_y[i] = o.y, s.org_z[i] = o.z;
                s.dir_x[i] = d.x, s.dir_y[i] = d.y, s.dir_z[i] = d.z;
                s.tnear[i] = 0;
                s.tfar[i] = length;
                s.mask[i] = 0xFFFFFFFFu;
                s.id[i] = static_cast<unsigned>(i);
                s.flags[i] = 0;
                s.time[i] = 0;
              }
              if (!packet_shadows) continue;
              rtcInitIntersectContext(&context);
              context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
              rtcOccluded8(lit, b.scene, &context, &s);
            }
          }
        return n;
      });
}

}  // namespace

int main(int argc, char** argv) {
  std::string path = ZS_SOURCE_DIR "/bench/scenes/bunny.toml";
  int threads = 2, repeat = 7, size = 0;
  bool shadows = false, robust = false, packets = false, packet_shadows = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--threads") threads = std::stoi(next());
    else if (a == "--repeat") repeat = std::stoi(next());
    else if (a == "--size") size = std::stoi(next());
    else if (a == "--shadows") shadows = true;
    else if (a == "--robust") robust = true;
    else if (a == "--packets") packets = true;
    else if (a == "--packet-shadows") packets = packet_shadows = true;
    else if (a[0] != '-') path = a;
    else {
      std::fprintf(stderr,
                   "usage: zs_bench_embree_bare [SCENE.toml] [--threads T] [--repeat N] "
                   "[--size PIXELS] [--shadows] [--robust] [--packets] [--packet-shadows]\n");
      return 2;
    }
  }
  // The renderer's switches from the ZS_* variables, as `zeroset render` reads them.
  const zs::Tuning tuning = zs::read_tuning("");
  zs::SceneOverrides overrides;
  overrides.samples = 1;
  zs::apply_tuning(tuning, overrides);
  if (size > 0) overrides.width = overrides.height = size;
  const zs::Scene scene = zs::build_scene(zs::read_scene_file(path), overrides);
  const zs::Camera camera(scene.desc.camera, scene.desc.render.width, scene.desc.render.height);
  const Bare bare = build_bare(scene, robust);
  zs::RenderOptions options;
  options.threads = threads;
  // As `zeroset render -o x.png` renders: colour only, no depth/normal/work planes.
  options.planes = zs::FilmPlanes::colour_only();
  zs::apply_tuning(tuning, options);

  std::vector<double> bare_s, ours_s, ours_loop_s, bare_cpu, ours_cpu;
  long bare_hits = 0;
  uint64_t ours_hits = 0, ours_rays = 0;
  for (int k = 0; k < repeat; ++k) {
    const auto t0 = clock_type::now();
    const double cpu0 = process_cpu_seconds();
    bare_hits = packets ? trace_bare_packets(bare, scene, camera, threads, shadows, packet_shadows)
                        : trace_bare(bare, scene, camera, threads, shadows);
    bare_cpu.push_back(process_cpu_seconds() - cpu0);
    bare_s.push_back(std::chrono::duration<double>(clock_type::now() - t0).count());
    const zs::RenderResult r = zs::render(scene, options);
    ours_s.push_back(r.stats.seconds + r.stats.setup_seconds);
    ours_loop_s.push_back(r.stats.seconds);
    ours_cpu.push_back(r.stats.cpu_seconds);
    ours_hits = r.stats.hits;
    ours_rays = r.stats.primary_rays + r.stats.shadow_rays + r.stats.reflection_rays;
  }
  const double pixels = static_cast<double>(scene.desc.render.width) * scene.desc.render.height;
  const double b = median(bare_s), o = median(ours_loop_s);
  fmt::print("scene {} ({}x{}, 1 spp, {} threads, {} repetitions, bare {}{}{})\n", path,
             scene.desc.render.width, scene.desc.render.height, threads, repeat,
             shadows ? "camera + shadow rays" : "camera rays only", robust ? ", ROBUST" : "",
             packet_shadows ? ", rtcIntersect8 + rtcOccluded8" : packets ? ", rtcIntersect8" : "");
  fmt::print("bare    median {:8.2f} ms  {:6.2f} Mpixels/s  hits {}\n", 1e3 * b, pixels / b / 1e6,
             bare_hits);
  fmt::print("zeroset median {:8.2f} ms  {:6.2f} Mpixels/s  hits {}  rays {} (pixel loop; +setup "
             "median {:.2f} ms)\n",
             1e3 * o, pixels / o / 1e6, ours_hits, ours_rays, 1e3 * (median(ours_s) - o));
  fmt::print("ratio   zeroset throughput / bare = {:.3f}\n", b / o);
  // On a shared machine wall time includes the wait for a core; CPU time does not.
  const double bc = median(bare_cpu), oc = median(ours_cpu);
  // Each repetition runs the two sides back to back: the median of the per-repetition ratios
  // cancels most of the load's drift between repetitions.
  std::vector<double> pair_ratio;
  for (size_t k = 0; k < bare_cpu.size(); ++k) pair_ratio.push_back(bare_cpu[k] / ours_cpu[k]);
  fmt::print("cpu     bare median {:.2f} ms, zeroset median {:.2f} ms: ratio {:.3f}; median of "
             "per-repetition ratios {:.3f}\n",
             1e3 * bc, 1e3 * oc, bc / oc, median(pair_ratio));
  rtcReleaseScene(bare.scene);
  rtcReleaseDevice(bare.device);
  return 0;
}
