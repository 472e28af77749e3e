// zs_bench_triangles: the bunny (Debian's libcgal-demo, build/data or $ZS_DATA_DIR) at 1024², 1
// sample, no lights (primary rays only, flat colour), through the whole zeroset render, against a
// bare loop of rtcIntersect1 over the same camera rays into a plain Embree triangle scene of the
// same mesh; zeroset shades with its default lights, so its rays include the shadow rays. Names: triangles/bunny/<zeroset|bare_rtcIntersect1>/threads:<n>. Mrays_s = primary
// rays per second of wall time (the pixel loop for zeroset; the ray loop for the bare one).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <embree3/rtcore.h>
#include <fmt/format.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "geom/mesh.h"
#include "render/camera.h"
#include "render/integrator.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace zs::bench {
namespace {

constexpr int size = 1024;

std::string bunny_path() {
  const char* env = std::getenv("ZS_DATA_DIR");
  const std::filesystem::path data = env && *env ? std::filesystem::path(env)
                                                 : std::filesystem::path(ZS_SOURCE_DIR) / "build" / "data";
  return (data / "cgal" / "meshes" / "bunny00.off").string();
}

struct Bunny {
  TriangleMesh mesh;
  CameraDesc camera;
  std::string scene_text;
};

const Bunny& bunny() {
  static const Bunny b = [] {
    Bunny r;
    r.mesh = load_mesh(bunny_path());
    glm::dvec3 lo(INFINITY), hi(-INFINITY);
    for (const auto& p : r.mesh.positions) {
      lo = glm::min(lo, glm::dvec3(p));
      hi = glm::max(hi, glm::dvec3(p));
    }
    const glm::dvec3 centre = 0.5 * (lo + hi);
    const double extent = glm::length(hi - lo);
    r.camera.eye = centre + glm::dvec3(0, 0.2, 1.6) * extent;
    r.camera.target = centre;
    r.camera.fov = 40;
    r.scene_text = fmt::format(
        "[render]\nwidth = {0}\nheight = {0}\nsamples = 1\n[camera]\neye = [{1}, {2}, {3}]\n"
        "target = [{4}, {5}, {6}]\nfov = 40\n[[object]]\nmesh = \"{7}\"\n",
        size, r.camera.eye.x, r.camera.eye.y, r.camera.eye.z, centre.x, centre.y, centre.z,
        bunny_path());
    return r;
  }();
  return b;
}

void zeroset_render(benchmark::State& state) {
  if (!std::filesystem::exists(bunny_path())) {
    state.SkipWithError("bunny00.off absent: run scripts/fetch-data");
    return;
  }
  // No [[light]]: the default lights shade it; their shadow rays count as rays.
  std::string text = bunny().scene_text;
  const Scene scene = build_scene(parse_scene_text(text, "bench:bunny.toml"));
  RenderOptions options;
  options.threads = static_cast<int>(state.range(0));
  // Embree's ISA as the bare loop's (the library reads no variable itself).
  if (const char* config = std::getenv("ZS_EMBREE_CONFIG")) options.embree_config = config;
  double rays = 0, seconds = 0;
  for (auto _ : state) {
    RenderResult result = render(scene, options);
    benchmark::DoNotOptimize(result.film);
    rays += static_cast<double>(result.stats.primary_rays + result.stats.shadow_rays);
    seconds += result.stats.seconds;
  }
  state.counters["Mrays_s"] = benchmark::Counter(rays / seconds * 1e-6);
}

void bare_loop(benchmark::State& state) {
  if (!std::filesystem::exists(bunny_path())) {
    state.SkipWithError("bunny00.off absent: run scripts/fetch-data");
    return;
  }
  const Bunny& b = bunny();
  const char* config = std::getenv("ZS_EMBREE_CONFIG");
  RTCDevice device = rtcNewDevice(config && *config ? config : nullptr);
  RTCScene scene = rtcNewScene(device);
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), b.mesh.vertex_count()));
  for (size_t i = 0; i < b.mesh.vertex_count(); ++i) {
    v[3 * i] = b.mesh.positions[i].x;
    v[3 * i + 1] = b.mesh.positions[i].y;
    v[3 * i + 2] = b.mesh.positions[i].z;
  }
  auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(uint32_t), b.mesh.triangle_count()));
  std::copy(b.mesh.indices.begin(), b.mesh.indices.end(), idx);
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(scene);
  const Camera camera(b.camera, size, size);
  tbb::task_arena arena(static_cast<int>(state.range(0)));
  double rays = 0, seconds = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    std::atomic<long> hits{0};
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<int>(0, size, 16), [&](const tbb::blocked_range<int>& rows) {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        long local = 0;
        for (int y = rows.begin(); y != rows.end(); ++y)
          for (int x = 0; x < size; ++x) {
            const CameraRay r = camera.ray(x + 0.5, y + 0.5);
            RTCRayHit h{};
            h.ray.org_x = static_cast<float>(r.origin.x);
            h.ray.org_y = static_cast<float>(r.origin.y);
            h.ray.org_z = static_cast<float>(r.origin.z);
            h.ray.dir_x = static_cast<float>(r.direction.x);
            h.ray.dir_y = static_cast<float>(r.direction.y);
            h.ray.dir_z = static_cast<float>(r.direction.z);
            h.ray.tfar = INFINITY;
            h.ray.mask = 0xFFFFFFFFu;
            h.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(scene, &context, &h);
            local += h.hit.geomID != RTC_INVALID_GEOMETRY_ID;
          }
        hits += local;
      });
    });
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    rays += static_cast<double>(size) * size;
    benchmark::DoNotOptimize(hits.load());
  }
  state.counters["Mrays_s"] = benchmark::Counter(rays / seconds * 1e-6);
  rtcReleaseScene(scene);
  rtcReleaseDevice(device);
}

BENCHMARK(zeroset_render)->Name("triangles/bunny/zeroset")->ArgName("threads")->Arg(1)->Arg(2)
    ->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(bare_loop)->Name("triangles/bunny/bare_rtcIntersect1")->ArgName("threads")->Arg(1)->Arg(2)
    ->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace zs::bench
