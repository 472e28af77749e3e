// zs_bench_floor: the per-ray floor under an implicit scene's frame — what the same camera and
// shadow rays cost through Embree with user geometry when finding the root costs nothing. It
// reads one scene (default bench/scenes/kummer.toml), renders it once with zeroset for the
// answers (each pixel's hit depth and normal), then times, alternately in one process:
//
//   floor   a bare Embree scene with one user geometry per implicit object (its world box,
//           shifted by the eye as EmbreeScene does) and rtcIntersect1 for the renderer's camera
//           rays over the renderer's 16×16 tiles on T threads. The intersect callback converts
//           the ray to double and clips it against the object's bounds — the glue every ray
//           pays before a root finder runs — and reports the hit zeroset found for that pixel,
//           so the same pixels hit. Each hit then sends one rtcOccluded1 per light in front of
//           its normal, whose callback clips the same way and answers "not occluded".
//           Nothing else: no root finding, no normals, no shading, no film.
//           With --direct, the floor of today's default design instead (accel/object_list): no
//           Embree, each camera ray and shadow ray made in double and clipped against every
//           object's bounds. With --wide, today's packets: the camera rays of each 8×1 block,
//           and each light's shadow rays of the block, clipped as one vector pass
//           (Bounds::clip_rays) — the floor of the rays-in-lanes design.
//   zeroset zs::render() of the same scene, colour only, as `zeroset render -o x.png`.
//
// It prints both CPU times (medians of --repeat), the rays each traced, and the throughput the
// floor alone would allow on T threads: the ceiling of any design that asks a user-geometry
// callback for every ray (or, with --direct, that makes and clips every ray one by one).
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <embree3/rtcore.h>
#include <fmt/format.h>
#include <glm/geometric.hpp>

#include "accel/embree_scene.h"
#include "app/tuning.h"
#include "bare_loop.h"
#include "geom/bounds.h"
#include "geom/implicit.h"
#include "render/camera.h"
#include "render/integrator.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace {

/// What the callbacks of one user geometry need: the object's bounds and the eye shift.
struct FloorObject {
  const zs::ImplicitObject* object = nullptr;
  glm::dvec3 frame_origin{0};
  std::pair<glm::dvec3, glm::dvec3> box;  ///< world box, unshifted
};

/// The intersect context with the answers for the rays in flight, by ray id (+inf: a miss).
struct FloorContext {
  RTCIntersectContext context;
  float answer_t[8] = {};
};

struct Floor {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<FloorObject> objects;
  glm::dvec3 origin{0};
};

/// The double-precision ray in world coordinates and its clip against the bounds: the glue of
/// the renderer's user-geometry callback and ImplicitObject::local_query before a root finder.
bool clipped(const FloorObject& o, RTCRayN* rays, unsigned n, unsigned i) {
  const glm::dvec3 org(RTCRayN_org_x(rays, n, i), RTCRayN_org_y(rays, n, i), RTCRayN_org_z(rays, n, i));
  const glm::dvec3 dir(RTCRayN_dir_x(rays, n, i), RTCRayN_dir_y(rays, n, i), RTCRayN_dir_z(rays, n, i));
  const auto span = o.object->bounds().clip(org + o.frame_origin, dir, RTCRayN_tnear(rays, n, i),
                                            RTCRayN_tfar(rays, n, i));
  return span.has_value();
}

void floor_bounds(const RTCBoundsFunctionArguments* args) {
  const auto* o = static_cast<const FloorObject*>(args->geometryUserPtr);
  glm::dvec3 lo = o->box.first - o->frame_origin, hi = o->box.second - o->frame_origin;
  // The renderer's box (accel/user_geometry): widened by a millionth of its size and 2⁻²⁰ of its
  // largest coordinate, then rounded outward to float.
  const double reach = std::max({std::abs(lo.x), std::abs(lo.y), std::abs(lo.z), std::abs(hi.x),
                                 std::abs(hi.y), std::abs(hi.z)});
  const glm::dvec3 margin(1e-6 * glm::length(hi - lo) + std::ldexp(reach, -20));
  lo -= margin;
  hi += margin;
  RTCBounds* b = args->bounds_o;
  b->lower_x = std::nextafter(static_cast<float>(lo.x), -INFINITY);
  b->lower_y = std::nextafter(static_cast<float>(lo.y), -INFINITY);
  b->lower_z = std::nextafter(static_cast<float>(lo.z), -INFINITY);
  b->upper_x = std::nextafter(static_cast<float>(hi.x), INFINITY);
  b->upper_y = std::nextafter(static_cast<float>(hi.y), INFINITY);
  b->upper_z = std::nextafter(static_cast<float>(hi.z), INFINITY);
}

void floor_intersect(const RTCIntersectFunctionNArguments* args) {
  const auto* o = static_cast<const FloorObject*>(args->geometryUserPtr);
  const auto* c = reinterpret_cast<const FloorContext*>(args->context);
  RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, args->N);
  RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    if (!args->valid[i] || !clipped(*o, rays, args->N, i)) continue;
    const float t = c->answer_t[RTCRayN_id(rays, args->N, i)];
    if (!(t < RTCRayN_tfar(rays, args->N, i))) continue;
    RTCRayN_tfar(rays, args->N, i) = t;
    RTCHitN_geomID(hits, args->N, i) = args->geomID;
    RTCHitN_primID(hits, args->N, i) = args->primID;
  }
}

void floor_occluded(const RTCOccludedFunctionNArguments* args) {
  const auto* o = static_cast<const FloorObject*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i)
    if (args->valid[i]) (void)clipped(*o, args->ray, args->N, i);  // never occluded
}

Floor build_floor(const zs::Scene& scene) {
  Floor f;
  const char* config = std::getenv("ZS_EMBREE_CONFIG");
  f.device = rtcNewDevice(config && *config ? config : nullptr);
  f.scene = rtcNewScene(f.device);
  f.origin = scene.desc.camera.eye;
  f.objects.reserve(scene.objects.size());
  for (const auto& object : scene.objects) {
    f.objects.push_back({object.get(), f.origin, object->world_box()});
    RTCGeometry g = rtcNewGeometry(f.device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(g, 1);
    rtcSetGeometryUserData(g, &f.objects.back());
    rtcSetGeometryBoundsFunction(g, floor_bounds, nullptr);
    rtcSetGeometryIntersectFunction(g, floor_intersect);
    rtcSetGeometryOccludedFunction(g, floor_occluded);
    rtcCommitGeometry(g);
    rtcAttachGeometry(f.scene, g);
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(f.scene);
  return f;
}

/// The renderer's shadow ray from a pixel's answer towards `light` (in the eye-shifted frame):
/// false when the light is behind the answer's normal.
bool shadow_ray(const Floor& f, const zs::CameraRay& cr, float t, const std::array<float, 3>& normal,
                const zs::Light& light, glm::vec3& from, glm::vec3& direction, float& length) {
  glm::dvec3 ng(normal[0], normal[1], normal[2]);
  if (glm::dot(ng, cr.direction) > 0) ng = -ng;
  const glm::dvec3 p = cr.origin + static_cast<double>(t) * cr.direction + 1e-6 * ng;
  glm::dvec3 l = light.directional ? -light.direction : light.position - p;
  const double distance = light.directional ? std::numeric_limits<double>::infinity() : glm::length(l);
  l = glm::normalize(l);
  if (glm::dot(ng, l) <= 0) return false;
  from = glm::vec3(p - f.origin);
  direction = glm::vec3(l);
  length = static_cast<float>(distance);
  return true;
}

/// A tile's rays one by one (rtcIntersect1, rtcOccluded1); returns the rays traced.
long tile_single(const Floor& f, const zs::Scene& scene, const zs::Camera& camera, const zs::Film& answers,
                 int x0, int y0, int x1, int y1, FloorContext& fc) {
  long n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const zs::CameraRay cr = camera.ray(x + 0.5, y + 0.5);
      RTCRayHit rh = zs_bench::camera_rayhit(cr, f.origin);
      rtcInitIntersectContext(&fc.context);
      fc.answer_t[0] = answers.depth(x, y);
      rtcIntersect1(f.scene, &fc.context, &rh);
      ++n;
      if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
      for (const zs::Light& light : scene.lights) {
        glm::vec3 from, d;
        float length = 0;
        if (!shadow_ray(f, cr, rh.ray.tfar, answers.normal(x, y), light, from, d, length)) continue;
        RTCRay s{};
        s.org_x = from.x, s.org_y = from.y, s.org_z = from.z;
        s.dir_x = d.x, s.dir_y = d.y, s.dir_z = d.z;
        s.tfar = length;
        s.mask = 0xFFFFFFFFu;
        rtcInitIntersectContext(&fc.context);
        rtcOccluded1(f.scene, &fc.context, &s);
        ++n;
      }
    }
  return n;
}

/// A tile's rays by 8×1 pixel blocks (rtcIntersect8, then one rtcOccluded8 per light, coherent
/// flag), as the renderer's packets would send them; returns the rays traced.
long tile_packets(const Floor& f, const zs::Scene& scene, const zs::Camera& camera, const zs::Film& answers,
                  int x0, int y0, int x1, int y1, FloorContext& fc) {
  long n = 0;
  for (int y = y0; y < y1; ++y)
    for (int xb = x0; xb < x1; xb += 8) {
      RTCRayHit8 rh{};
      alignas(32) int valid[8];
      zs::CameraRay cr[8];
      for (int i = 0; i < 8; ++i) {
        const int x = std::min(xb + i, x1 - 1);
        valid[i] = xb + i < x1 ? -1 : 0;
        cr[i] = camera.ray(x + 0.5, y + 0.5);
        zs_bench::set_camera_lane(rh, i, cr[i], f.origin);
        fc.answer_t[i] = answers.depth(x, y);
        if (valid[i]) ++n;
      }
      rtcInitIntersectContext(&fc.context);
      fc.context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      rtcIntersect8(valid, f.scene, &fc.context, &rh);
      for (const zs::Light& light : scene.lights) {
        RTCRay8 s{};
        alignas(32) int lit[8];
        for (int i = 0; i < 8; ++i) {
          glm::vec3 from(0), d(0, 0, 1);
          float length = 0;
          lit[i] = valid[i] && rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID &&
                           shadow_ray(f, cr[i], rh.ray.tfar[i], answers.normal(std::min(xb + i, x1 - 1), y),
                                      light, from, d, length)
                       ? -1
                       : 0;
          if (!lit[i]) continue;
          ++n;
          s.org_x[i] = from.x, s.org_y[i] = from.y, s.org_z[i] = from.z;
          s.dir_x[i] = d.x, s.dir_y[i] = d.y, s.dir_z[i] = d.z;
          s.tfar[i] = length;
          s.mask[i] = 0xFFFFFFFFu;
          s.id[i] = static_cast<unsigned>(i);
        }
        rtcInitIntersectContext(&fc.context);
        fc.context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        rtcOccluded8(lit, f.scene, &fc.context, &s);
      }
    }
  return n;
}

/// A tile's rays without Embree, as the renderer's direct traversal (accel/object_list) sends
/// them: each camera ray in double clipped against every object's bounds, then per light a
/// shadow ray from the pixel's answer clipped the same way. Returns the rays traced plus the
/// clips that met a box (so nothing is optimised away).
long tile_direct(const zs::Scene& scene, const zs::Camera& camera, const zs::Film& answers, int x0,
                 int y0, int x1, int y1) {
  long n = 0, met = 0;
  auto clip_all = [&](const glm::dvec3& o, const glm::dvec3& d, double t1) {
    for (const auto& object : scene.objects) met += object->bounds().clip(o, d, 0, t1).has_value();
  };
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const zs::CameraRay cr = camera.ray(x + 0.5, y + 0.5);
      ++n;
      clip_all(cr.origin, cr.direction, std::numeric_limits<double>::infinity());
      const double t = answers.depth(x, y);
      if (!std::isfinite(t)) continue;
      const std::array<float, 3>& normal = answers.normal(x, y);
      glm::dvec3 ng(normal[0], normal[1], normal[2]);
      if (glm::dot(ng, cr.direction) > 0) ng = -ng;
      const glm::dvec3 p = cr.origin + t * cr.direction + 1e-6 * ng;
      for (const zs::Light& light : scene.lights) {
        const glm::dvec3 l = light.directional ? -light.direction : light.position - p;
        if (glm::dot(ng, l) <= 0) continue;
        ++n;
        clip_all(p, glm::normalize(l), light.directional ? INFINITY : glm::length(l));
      }
    }
  return n + (met < 0);
}

/// A tile's rays as today's packets send them (`--wide`, the rays-in-lanes design): each 8×1
/// block's camera rays clipped against every object's bounds as one vector pass
/// (Bounds::clip_rays), then per light the block's shadow rays from the pixels' answers, clipped
/// the same way. Returns the rays traced plus the clips that met a box.
long tile_wide(const zs::Scene& scene, const zs::Camera& camera, const zs::Film& answers, int x0,
               int y0, int x1, int y1) {
  constexpr int lanes = zs::Bounds::max_clip_rays;
  long n = 0, met = 0;
  auto clip_all = [&](const zs::ClipRays8& in, int count) {
    zs::ClipRanges8 out;
    for (const auto& object : scene.objects) {
      object->bounds().clip_rays(in, out);
      met += std::popcount(out.inside & ((1u << count) - 1));
    }
  };
  auto set = [](zs::ClipRays8& in, int l, const glm::dvec3& o, const glm::dvec3& d, double t1) {
    in.ox[l] = o.x, in.oy[l] = o.y, in.oz[l] = o.z;
    in.dx[l] = d.x, in.dy[l] = d.y, in.dz[l] = d.z;
    in.t_min[l] = 0, in.t_max[l] = t1;
  };
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; x += lanes) {
      const int count = std::min(lanes, x1 - x);
      zs::ClipRays8 camera_rays{};
      zs::CameraRay rays[lanes];
      for (int l = 0; l < lanes; ++l) {
        rays[l] = camera.ray(x + std::min(l, count - 1) + 0.5, y + 0.5);
        set(camera_rays, l, rays[l].origin, rays[l].direction, std::numeric_limits<double>::infinity());
      }
      n += count;
      clip_all(camera_rays, count);
      for (const zs::Light& light : scene.lights) {
        zs::ClipRays8 shadow{};
        int m = 0;
        for (int l = 0; l < count; ++l) {
          const double t = answers.depth(x + l, y);
          if (!std::isfinite(t)) continue;
          const std::array<float, 3>& normal = answers.normal(x + l, y);
          glm::dvec3 ng(normal[0], normal[1], normal[2]);
          if (glm::dot(ng, rays[l].direction) > 0) ng = -ng;
          const glm::dvec3 p = rays[l].origin + t * rays[l].direction + 1e-6 * ng;
          const glm::dvec3 to = light.directional ? -light.direction : light.position - p;
          if (glm::dot(ng, to) <= 0) continue;
          set(shadow, m++, p, glm::normalize(to), light.directional ? INFINITY : glm::length(to));
        }
        if (m == 0) continue;
        for (int l = m; l < lanes; ++l) set(shadow, l, {shadow.ox[0], shadow.oy[0], shadow.oz[0]},
                                             {shadow.dx[0], shadow.dy[0], shadow.dz[0]}, shadow.t_max[0]);
        n += m;
        clip_all(shadow, m);
      }
    }
  return n + (met < 0);
}

/// One frame of the floor loop over the renderer's tiles; returns the rays traced.
long trace_floor(const Floor& f, const zs::Scene& scene, const zs::Camera& camera, const zs::Film& answers,
                 int threads, bool packets, bool direct, bool wide) {
  return zs_bench::over_tiles<FloorContext>(scene, threads, [&](int x0, int y0, int x1, int y1, FloorContext& fc) {
    if (wide) return tile_wide(scene, camera, answers, x0, y0, x1, y1);
    if (direct) return tile_direct(scene, camera, answers, x0, y0, x1, y1);
    return packets ? tile_packets(f, scene, camera, answers, x0, y0, x1, y1, fc)
                   : tile_single(f, scene, camera, answers, x0, y0, x1, y1, fc);
  });
}

}  // namespace

int main(int argc, char** argv) {
  std::string path = ZS_SOURCE_DIR "/bench/scenes/kummer.toml";
  int threads = 2, repeat = 7;
  bool packets = false, direct = false, wide = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--threads") threads = std::stoi(next());
    else if (a == "--repeat") repeat = std::stoi(next());
    else if (a == "--packets") packets = true;
    else if (a == "--direct") direct = true;
    else if (a == "--wide") wide = true;
    else if (a[0] != '-') path = a;
    else {
      std::fprintf(stderr, "usage: zs_bench_floor [SCENE.toml] [--threads T] [--repeat N] [--packets | --direct | --wide]\n");
      return 2;
    }
  }
  // The renderer's switches from the ZS_* variables, as `zeroset render` reads them.
  const zs::Tuning tuning = zs::read_tuning("");
  zs::SceneOverrides overrides;
  overrides.samples = 1;
  zs::apply_tuning(tuning, overrides);
  const zs::Scene scene = zs::build_scene(zs::read_scene_file(path), overrides);
  if (!scene.meshes.empty()) {
    std::fprintf(stderr, "zs_bench_floor: %s has meshes; the floor is for implicit-only scenes\n", path.c_str());
    return 2;
  }
  const zs::Camera camera(scene.desc.camera, scene.desc.render.width, scene.desc.render.height);
  zs::RenderOptions answer_options;
  answer_options.threads = threads;
  zs::apply_tuning(tuning, answer_options);
  const zs::RenderResult answers = zs::render(scene, answer_options);  // depth and normal planes
  const Floor floor = build_floor(scene);
  zs::RenderOptions options;
  options.threads = threads;
  options.planes = zs::FilmPlanes::colour_only();
  zs::apply_tuning(tuning, options);

  std::vector<double> floor_cpu, ours_cpu;
  long floor_rays = 0;
  uint64_t ours_rays = 0;
  for (int k = 0; k < repeat; ++k) {
    const double cpu0 = zs_bench::process_cpu_seconds();
    floor_rays = trace_floor(floor, scene, camera, answers.film, threads, packets, direct, wide);
    floor_cpu.push_back(zs_bench::process_cpu_seconds() - cpu0);
    const zs::RenderResult r = zs::render(scene, options);
    ours_cpu.push_back(r.stats.cpu_seconds);
    ours_rays = r.stats.primary_rays + r.stats.shadow_rays + r.stats.reflection_rays;
  }
  const double fc = zs_bench::median(floor_cpu), oc = zs_bench::median(ours_cpu);
  fmt::print("scene {} ({}x{}, 1 spp, {} threads, {} repetitions, floor by {})\n", path,
             scene.desc.render.width, scene.desc.render.height, threads, repeat,
             wide      ? "8-ray packets' vector clips against every object's bounds (rays in lanes)"
             : direct  ? "double clips against every object's bounds, no Embree (the direct traversal)"
             : packets ? "rtcIntersect8 + rtcOccluded8"
                       : "rtcIntersect1 + rtcOccluded1");
  fmt::print("floor   median {:7.1f} CPU-ms  rays {}  {:5.1f} ns/ray  ceiling {:5.1f} Mrays/s on {} threads\n",
             1e3 * fc, floor_rays, 1e9 * fc / static_cast<double>(floor_rays),
             threads * static_cast<double>(floor_rays) / fc / 1e6, threads);
  fmt::print("zeroset median {:7.1f} CPU-ms  rays {}  {:5.1f} ns/ray  {:5.1f} Mrays/s of CPU on {} threads\n",
             1e3 * oc, ours_rays, 1e9 * oc / static_cast<double>(ours_rays),
             threads * static_cast<double>(ours_rays) / oc / 1e6, threads);
  fmt::print("share   the floor is {:.0f} % of zeroset's frame\n", 100 * fc / oc);
  rtcReleaseScene(floor.scene);
  rtcReleaseDevice(floor.device);
  return 0;
}
