#include "render/integrator.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include <glm/geometric.hpp>
#include <sys/resource.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include "accel/embree_scene.h"
#include "image/image_io.h"
#include "image/srgb8.h"
#include "render/camera.h"
#include "render/coherent_camera.h"
#include "render/coherent_shadow.h"
#include "render/environment.h"
#include "render/packet.h"
#include "render/packet_shade.h"
#include "render/phong.h"
#include "render/progress.h"
#include "render/volume.h"

namespace zs {
namespace {

struct TileStats {
  RenderStats render;
  ShadeStats shade;
  ObjectStats objects;
};

/// Adds the counts of `t` into `into` (both of the same objects).
void add(TileStats& into, const TileStats& t) {
  for (size_t i = 0; i < t.objects.size(); ++i) into.objects[i] += t.objects[i];
  into.render.primary_rays += t.render.primary_rays;
  into.render.camera_packets += t.render.camera_packets;
  into.render.hits += t.render.hits;
  into.render.misses += t.render.misses;
  into.render.reflection_rays += t.render.reflection_rays;
  into.render.clamped_radiance += t.render.clamped_radiance;
  into.shade.shadow_rays += t.shade.shadow_rays;
  into.shade.shadow_packets += t.shade.shadow_packets;
  into.shade.singular_normals += t.shade.singular_normals;
  into.shade.volume += t.shade.volume;
}

/// A worker thread's statistics: the tile it is tracing, and the sum of the tiles it traced.
/// Counts and maxima sum to the same totals in any order, so the workers' sums give the totals
/// of any partition of the tiles; the one floating-point sum (VolumeStats::doubling_sum) is
/// kept per tile and added in tile order. (A TileStats per tile, ~450 bytes and an allocation
/// each, was 4096 of them at 1024²: ~600 page faults in the main thread before the loop.)
struct WorkerStats {
  TileStats tile, sum;
  /// The worker's packet shader (with packet shading), reused tile after tile: its lanes'
  /// arrays are ~6 KB that a shader made per tile zeroed 1024 times a 512² frame.
  std::unique_ptr<PacketShader> shader;
  /// The same for the probe tiles' shading without the lights' spans (made on the first one).
  std::unique_ptr<PacketShader> probe_shader;
  SpansProbe probe;
};

double radical_inverse_base2(uint32_t k) {
  // Reverse the bits of k: the van der Corput sequence.
  k = (k << 16) | (k >> 16);
  k = ((k & 0x00ff00ffu) << 8) | ((k & 0xff00ff00u) >> 8);
  k = ((k & 0x0f0f0f0fu) << 4) | ((k & 0xf0f0f0f0u) >> 4);
  k = ((k & 0x33333333u) << 2) | ((k & 0xccccccccu) >> 2);
  k = ((k & 0x55555555u) << 1) | ((k & 0xaaaaaaaau) >> 1);
  return k * 0x1p-32;
}

/// User + system CPU time of the process so far, all threads.
double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return seconds(u.ru_utime) + seconds(u.ru_stime);
}

struct TileGrid {
  int size, columns, rows;
  int count() const { return columns * rows; }
};

/// A pixel's colour as the film stores it: the sRGB codes (a film of codes) or linear RGBA.
struct FilmColour {
  std::array<uint8_t, 3> codes{};
  std::array<float, 4> rgba{};
  uint64_t clamped = 0;  ///< channels film_radiance changed
};

/// What the pixel loop reads: the scene and what was built for it.
struct Context {
  const Scene& scene;
  const EmbreeScene& accel;
  const Camera& camera;
  const Environment* environment;  ///< null: rays that leave see the background colour
  const ShadeContext& shading;
  const CoherentCamera* coherent = nullptr;  ///< primary rays' polynomial restrictions
  PacketShape packets{};  ///< camera rays by packets of this pixel block, or one by one
  bool packet_shading = false;  ///< packets' hits shaded together (render/packet_shade)
  // Per-frame constants the pixel loop would otherwise fetch or compute per pixel.
  FilmPlanes planes{};           ///< the film's (write_pixel)
  int samples = 1;               ///< per pixel
  double inv_samples = 1;        ///< 1 / samples, the factor of a pixel's average
  int max_depth = 0;             ///< mirror bounces ([render] max_depth)
  glm::dvec3 background{0};      ///< what an escaping ray sees without an environment
  const Srgb8Table* srgb8 = nullptr;  ///< the sRGB code table (image/srgb8), for a film of codes
  /// The film's colour of a pixel whose samples all missed, where that is one colour for the
  /// frame (no environment, no volume: each sample adds the background); null otherwise.
  const FilmColour* missed = nullptr;
  /// Camera rays read their tile's brick spans (false: a probe tile, RenderOptions::brick_spans_probe).
  bool camera_spans = true;
};

glm::dvec3 escaped(const Context& c, const glm::dvec3& direction, const RayCone& cone) {
  return c.environment ? c.environment->radiance(direction, cone.spread) : c.background;
}

/// The cone of a mirror ray leaving a hit at `distance` along a ray with cone `cone`: it starts
/// as wide as the cone was there and keeps its spread (render/footprint).
RayCone reflected_cone(const RayCone& cone, double distance) {
  return {cone.width_at(distance), cone.spread};
}

/// The volumes between o and the first opaque surface along d (render/volume); nothing to
/// march, and no work, when the scene has no volume.
VolumeSegment volumes_along(const Context& c, const glm::dvec3& o, const glm::dvec3& d,
                            const std::optional<SceneHit>& hit, TileStats& stats) {
  if (!c.shading.volumes) return {};
  return c.shading.volumes->march(o, d, 0, hit ? hit->root.t : std::numeric_limits<double>::infinity(),
                                  stats.shade.volume);
}

/// What a sample added to `color` since `before`, seen through `fog`.
void through_volumes(const VolumeSegment& fog, const glm::dvec3& before, glm::dvec3& color) {
  color = before + fog.color + fog.transmittance * (color - before);
}

/// Colour seen along a mirror-reflection ray with cone `cone`, following up to `depth` more
/// reflections.
glm::dvec3 reflected(const Context& c, const glm::dvec3& origin, const glm::dvec3& direction,
                     int depth, TileStats& stats, const RayCone& cone) {
  ++stats.render.reflection_rays;
  auto hit = c.accel.intersect(origin, direction, 0, std::numeric_limits<double>::infinity(),
                               stats.objects);
  const VolumeSegment fog = volumes_along(c, origin, direction, hit, stats);
  if (!hit) return fog.color + fog.transmittance * escaped(c, direction, cone);
  const ShadedSample s = shade(c.shading, *hit, direction, stats.objects, stats.shade, cone);
  glm::dvec3 color = s.color;
  if (depth > 0 && s.reflect != glm::dvec3(0)) {
    const glm::dvec3 r = direction - 2 * glm::dot(direction, s.normal) * s.normal;
    color += s.reflect * reflected(c, s.spawn_origin, r, depth - 1, stats,
                                   reflected_cone(cone, s.depth));
  }
  return fog.color + fog.transmittance * color;
}

/// What a pixel's samples add up to before the film gets it.
struct PixelSum {
  glm::dvec3 color{0}, normal{0};
  double depth = std::numeric_limits<double>::infinity();
  int hits = 0;
  uint64_t evals = 0, unresolved = 0, steps = 0;  ///< the pixel's work, when the film keeps it
};

/// Adds the shaded sample `s` of a camera ray's hit to `pixel`: reflections, volumes (`fog`,
/// marched before `color_before` was added to).
void add_shaded(const Context& c, const CameraRay& ray, const ShadedSample& s,
                const VolumeSegment& fog, const glm::dvec3& color_before, PixelSum& pixel,
                TileStats& stats) {
  glm::dvec3& color = pixel.color;
  ++stats.render.hits;
  ++pixel.hits;
  color += s.color;
  const int max_depth = c.max_depth;
  if (max_depth > 0 && s.reflect != glm::dvec3(0)) {
    const glm::dvec3 r = ray.direction - 2 * glm::dot(ray.direction, s.normal) * s.normal;
    color += s.reflect * reflected(c, s.spawn_origin, r, max_depth - 1, stats,
                                   reflected_cone(c.shading.camera_cone, s.depth));
  }
  if (c.shading.volumes) through_volumes(fog, color_before, color);
  pixel.normal += s.normal;
  pixel.depth = std::min(pixel.depth, s.depth);
}

/// Adds one camera sample, its hit already found, to `pixel`: shading (unless `shaded` gives
/// the hit's local shading already, read in place), reflections, volumes.
void add_sample(const Context& c, const CameraRay& ray, const std::optional<SceneHit>& hit,
                PixelSum& pixel, TileStats& stats, const ShadedSample* shaded = nullptr) {
  glm::dvec3& color = pixel.color;
  const glm::dvec3 color_before = color;
  if (!hit) {  // volumes to march only when the scene has them: the common miss has none
    ++stats.render.misses;
    color += escaped(c, ray.direction, c.shading.camera_cone);
    if (c.shading.volumes)
      through_volumes(volumes_along(c, ray.origin, ray.direction, hit, stats), color_before, color);
    return;
  }
  const VolumeSegment fog = volumes_along(c, ray.origin, ray.direction, hit, stats);
  if (shaded) return add_shaded(c, ray, *shaded, fog, color_before, pixel, stats);
  const ShadedSample s =
      shade(c.shading, *hit, ray.direction, stats.objects, stats.shade, c.shading.camera_cone);
  add_shaded(c, ray, s, fog, color_before, pixel, stats);
}

/// A colour channel as the film stores it: finite whatever the inputs did (NaN → 0, beyond
/// ±kMaxFilmRadiance → that bound), each change counted.
float film_radiance(double v, uint64_t& clamped) {
  if (std::abs(v) <= kMaxFilmRadiance) return static_cast<float>(v);
  ++clamped;
  return std::isnan(v) ? 0.0f : static_cast<float>(std::copysign(kMaxFilmRadiance, v));
}

/// The film's colour of the sum `p` of a pixel's samples, finite (film_radiance). In display
/// values ([render] shading_space) the average is a display value: the film, linear, gets its
/// decoded equivalent.
FilmColour film_colour(const Context& c, const PixelSum& p) {
  FilmColour f;
  const double inv = c.inv_samples;
  glm::vec3 rgb(film_radiance(p.color.r * inv, f.clamped), film_radiance(p.color.g * inv, f.clamped),
                film_radiance(p.color.b * inv, f.clamped));
  if (c.shading.display)
    for (int i = 0; i < 3; ++i) rgb[i] = srgb_decode(std::clamp(rgb[i], 0.0f, 1.0f));
  // A PNG's film holds the codes of these floats (the ones srgb8_rgb would encode) and no
  // linear colour: 3 bytes a pixel to fault in and write instead of 16.
  if (c.planes.srgb8) {
    const Srgb8Table& table = *c.srgb8;
    f.codes = {srgb8(rgb.r, table), srgb8(rgb.g, table), srgb8(rgb.b, table)};
  } else {
    f.rgba = {rgb.r, rgb.g, rgb.b, static_cast<float>(p.hits * inv)};
  }
  return f;
}

/// The film's pixel (x, y) from the sum `p` of its samples (film_colour; a pixel whose samples
/// all missed takes the frame's one such colour when it is constant, Context::missed).
void write_pixel(const Context& c, Film& film, int x, int y, const PixelSum& p,
                 uint64_t& clamped) {
  const FilmPlanes& planes = c.planes;
  const FilmColour colour = c.missed && p.hits == 0 ? *c.missed : film_colour(c, p);
  clamped += colour.clamped;
  if (planes.srgb8) film.srgb8(x, y) = colour.codes;
  else film.rgba(x, y) = colour.rgba;
  if (planes.depth) film.depth(x, y) = static_cast<float>(p.depth);
  if (planes.normal) {
    const double length = glm::length(p.normal);
    const glm::dvec3 n = length > 0 ? p.normal / length : glm::dvec3(0);
    film.normal(x, y) = {static_cast<float>(n.x), static_cast<float>(n.y), static_cast<float>(n.z)};
  }
  if (planes.evals) film.evals(x, y) = static_cast<float>(p.evals);
  if (planes.unresolved) film.unresolved(x, y) = static_cast<float>(p.unresolved);
  if (planes.steps) film.steps(x, y) = static_cast<float>(p.steps);
}

/// Work counters summed over the tile's objects (for the film's per-pixel work planes).
uint64_t tile_work(const TileStats& stats, uint64_t EvalStats::*counter) {
  uint64_t sum = 0;
  for (const EvalStats& e : stats.objects) sum += e.*counter;
  return sum;
}

void render_tile(const Context& c, const TileGrid& grid, int tile, Film& film, TileStats& stats,
                 PacketShader* shader) {
  set_embree_thread_state();
  const EmbreeScene& accel = c.accel;
  const Camera& camera = c.camera;
  const int samples = c.samples;
  const int x0 = (tile % grid.columns) * grid.size, y0 = (tile / grid.columns) * grid.size;
  const int x1 = std::min(x0 + grid.size, film.width()), y1 = std::min(y0 + grid.size, film.height());
  // Work per pixel: the counters' growth while the pixel is traced (only for a film that
  // keeps it).
  const bool count_work = c.planes.work();
  auto evals = [&stats] {
    return tile_work(stats, &EvalStats::evals) + tile_work(stats, &EvalStats::gradient_evals);
  };
  auto unresolved = [&stats] { return tile_work(stats, &EvalStats::unresolved); };
  auto steps = [&stats] { return tile_work(stats, &EvalStats::steps); };
  std::optional<CoherentCamera::Tile> coherent;
  if (c.coherent) coherent.emplace(*c.coherent, std::max(c.packets.lanes(), 1), c.camera_spans);
  if (c.packets.on()) {
    // Blocks of pixels, each sample of a block's pixels traced as one packet; every lane
    // shaded as a single ray is (with packet shading, the hits together, to the same bits). A
    // pixel's samples still add up in sample order.
    CameraPacket packet(accel, camera, coherent ? &*coherent : nullptr, c.packets, count_work);
    PixelSum sums[max_packet_width];
    for (int y = y0; y < y1; y += c.packets.height)
      for (int x = x0; x < x1; x += c.packets.width) {
        for (PixelSum& p : sums) p = {};
        for (int k = 0; k < samples; ++k) {
          double sx, sy;
          sample_offset(k, samples, sx, sy);
          packet.trace(x, y, x1, y1, sx, sy, stats.objects);
          stats.render.primary_rays += static_cast<uint64_t>(packet.count());
          ++stats.render.camera_packets;
          if (shader) shader->shade(packet, stats.objects, stats.shade);
          for (int lane = 0; lane < packet.count(); ++lane) {
            const uint64_t evals_before = count_work ? evals() : 0;
            const uint64_t unresolved_before = count_work ? unresolved() : 0;
            const uint64_t steps_before = count_work ? steps() : 0;
            add_sample(c, packet.ray(lane), packet.hit(lane), sums[lane], stats,
                       shader && packet.hit(lane) ? &shader->sample(lane) : nullptr);
            if (!count_work) continue;
            sums[lane].evals += evals() - evals_before + packet.lane_work(lane).evals;
            sums[lane].unresolved +=
                unresolved() - unresolved_before + packet.lane_work(lane).unresolved;
            sums[lane].steps += steps() - steps_before + packet.lane_work(lane).steps;
            if (!shader) continue;
            sums[lane].evals += shader->lane_work(lane).evals;
            sums[lane].unresolved += shader->lane_work(lane).unresolved;
            sums[lane].steps += shader->lane_work(lane).steps;
          }
        }
        for (int lane = 0; lane < packet.count(); ++lane)
          write_pixel(c, film, packet.pixel_x(lane), packet.pixel_y(lane), sums[lane],
                      stats.render.clamped_radiance);
      }
    return;
  }
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const uint64_t evals_before = count_work ? evals() : 0;
      const uint64_t unresolved_before = count_work ? unresolved() : 0;
      const uint64_t steps_before = count_work ? steps() : 0;
      PixelSum pixel;
      for (int k = 0; k < samples; ++k) {
        double sx, sy;
        sample_offset(k, samples, sx, sy);
        const CameraRay ray = camera.ray(x + sx, y + sy);
        ++stats.render.primary_rays;
        auto hit = accel.intersect(ray.origin, ray.direction, 0,
                                   std::numeric_limits<double>::infinity(), stats.objects,
                                   camera.pixel_spread(),
                                   coherent ? coherent->sources(x + sx, y + sy) : nullptr);
        add_sample(c, ray, hit, pixel, stats);
      }
      if (count_work) {
        pixel.evals = evals() - evals_before;
        pixel.unresolved = unresolved() - unresolved_before;
        pixel.steps = steps() - steps_before;
      }
      write_pixel(c, film, x, y, pixel, stats.render.clamped_radiance);
    }
  }
}

}  // namespace

SpansProbe& SpansProbe::operator+=(const SpansProbe& other) {
  for (int kind = 0; kind < 2; ++kind) {
    tiles[kind] += other.tiles[kind];
    seconds[kind] += other.seconds[kind];
  }
  return *this;
}

bool spans_probe_tile(int column, int row, int every) {
  return (column + 3 * row) % every == 0;
}

void sample_offset(int k, int n, double& sx, double& sy) {
  sx = (k + 0.5) / n;
  sy = radical_inverse_base2(static_cast<uint32_t>(k)) + 0.5 / n;
  if (sy >= 1) sy -= 1;
}

RenderResult render(const Scene& scene, const RenderOptions& options) {
  return render(scene, Camera(scene.desc.camera, scene.desc.render.width, scene.desc.render.height),
                options);
}

RenderResult render(const Scene& scene, const Camera& camera, const RenderOptions& options) {
  using clock = std::chrono::steady_clock;
  const RenderDesc& settings = scene.desc.render;
  RenderResult result;
  // render_tile writes every pixel of every plane the film holds (write_pixel).
  result.film = Film(settings.width, settings.height, options.planes, Film::Fill::unset);

  const auto setup_start = clock::now();
  std::vector<const ImplicitObject*> objects;
  for (const auto& o : scene.objects) objects.push_back(o.get());
  std::vector<MeshInstance> meshes;
  for (const auto& m : scene.meshes) meshes.push_back({m.mesh.get(), m.world_from_object});
  // Embree's float frame is centred on the camera: a scene far from the origin keeps its digits.
  const EmbreeScene accel(objects, meshes, scene.desc.camera.eye, options.traversal,
                          options.embree_config, options.wide);
  // Pay only for what the scene uses: no image anywhere, no texture system.
  const bool environment_images = scene.desc.environment.kind == EnvironmentDesc::Kind::latlong ||
                                  scene.desc.environment.kind == EnvironmentDesc::Kind::cubemap;
  const bool material_images =
      std::any_of(scene.materials.begin(), scene.materials.end(),
                  [](const Material& m) { return m.diffuse_texture.has_value(); });
  std::unique_ptr<TextureCache> textures;
  if (environment_images || material_images) textures = std::make_unique<TextureCache>();
  std::unique_ptr<Environment> environment;
  if (scene.desc.environment.kind != EnvironmentDesc::Kind::none)
    environment = std::make_unique<Environment>(scene.desc.environment, textures.get());
  ShadeContext shading(scene, accel, textures.get());
  // Ray cones only where an image is looked up (the cost stays zero without one): each sample
  // covers 1/samples of its pixel, so its cone is the pixel's over √samples.
  if (textures) {
    const double share = 1 / std::sqrt(static_cast<double>(settings.samples));
    shading.camera_cone = {camera.pixel_width() * share, camera.pixel_spread() * share};
  }
  std::unique_ptr<VolumeSet> volumes;
  if (!scene.volumes.empty()) volumes = std::make_unique<VolumeSet>(scene.volumes, scene.lights);
  shading.volumes = volumes.get();
  for (const Material& m : scene.materials)
    shading.material_texture.push_back(
        m.diffuse_texture ? textures->open(m.diffuse_texture->path.value, m.diffuse_texture->path.loc)
                          : -1);
  // The camera's and the lights' restrictions and spans side by side: each build is partly
  // serial (binning, a restriction per object), and they share nothing but the scene.
  ObjectStats coherent_stats(objects.size()), shadow_stats(objects.size());
  std::optional<const CoherentCamera> coherent_built;
  std::optional<const CoherentShadows> shadows_built;
  tbb::parallel_invoke(
      [&] {
        coherent_built.emplace(scene, camera, coherent_stats, options.coherent, options.root_hints,
                               options.brick_spans, options.brick_spans_share);
      },
      [&] {
        shadows_built.emplace(scene, shadow_stats, options.coherent && options.coherent_shadows,
                              options.brick_spans, options.brick_spans_share,
                              options.light_spans_node);
      });
  const CoherentCamera& coherent = *coherent_built;
  const CoherentShadows& shadows = *shadows_built;
  for (size_t i = 0; i < objects.size(); ++i) coherent_stats[i] += shadow_stats[i];
  if (shadows.serves_any()) shading.shadows = &shadows;
  Context context{scene, accel, camera, environment.get(), shading,
                        coherent.empty() ? nullptr : &coherent,
                        checked_packet_shape(options.packets),
                        packet_shading_on(options.packet_shadows),
                        result.film.planes(), settings.samples, 1.0 / settings.samples,
                        settings.max_depth, settings.background,
                        options.planes.srgb8 ? &srgb8_table() : nullptr};
  // A pixel that no sample hit, summed as add_sample sums its misses: its colour, once.
  FilmColour missed;
  if (!environment && !volumes) {
    PixelSum none;
    for (int k = 0; k < settings.samples; ++k) none.color += settings.background;
    missed = film_colour(context, none);
    context.missed = &missed;
  }
  // A probe's tiles without the spans: the camera's Tile leaves them out, and the lights'
  // sources are those of a render without them (CoherentShadows::sources).
  const int probe_every = options.brick_spans ? std::max(options.brick_spans_probe, 0) : 0;
  std::optional<ShadeContext> probe_shading;
  std::optional<Context> probe_context;
  if (probe_every > 0) {
    probe_shading.emplace(shading);
    probe_shading->light_spans = false;
    probe_context.emplace(Context{scene, accel, camera, environment.get(), *probe_shading,
                                  context.coherent, context.packets, context.packet_shading,
                                  context.planes, context.samples, context.inv_samples,
                                  context.max_depth, context.background, context.srgb8,
                                  context.missed, false});
  }
  const auto start = clock::now();
  const double cpu_start = process_cpu_seconds();

  const int size = settings.tile_size;
  const TileGrid grid{size, (settings.width + size - 1) / size, (settings.height + size - 1) / size};
  tbb::enumerable_thread_specific<WorkerStats> workers([&] {
    WorkerStats w;
    w.tile.objects.resize(objects.size());
    w.sum.objects.resize(objects.size());
    if (context.packets.on() && context.packet_shading)
      w.shader = std::make_unique<PacketShader>(shading, context.planes.work());
    return w;
  });
  // A probe's tile of either kind, timed (steady_clock: a few ns a tile).
  auto probe_tile = [&](int tile, WorkerStats& w) {
    const bool without = spans_probe_tile(tile % grid.columns, tile / grid.columns, probe_every);
    if (without && !w.probe_shader && context.packets.on() && context.packet_shading)
      w.probe_shader = std::make_unique<PacketShader>(*probe_shading, context.planes.work());
    const auto tile_start = clock::now();
    render_tile(without ? *probe_context : context, grid, tile, result.film, w.tile,
                without ? w.probe_shader.get() : w.shader.get());
    const int kind = without ? 0 : 1;
    ++w.probe.tiles[kind];
    w.probe.seconds[kind] += std::chrono::duration<double>(clock::now() - tile_start).count();
  };
  std::vector<double> doubling_sums(static_cast<size_t>(grid.count()), 0.0);
  Progress progress(grid.count(), options.progress);

  const int threads = options.threads > 0 ? options.threads : tbb::task_arena::automatic;
  tbb::task_arena arena(threads);
  arena.execute([&] {
    // A pixel's work depends only on the pixel, so any partition of tiles gives the same image.
    tbb::parallel_for(tbb::blocked_range<int>(0, grid.count(), 1),
                      [&](const tbb::blocked_range<int>& range) {
                        WorkerStats& w = workers.local();
                        for (int tile = range.begin(); tile != range.end(); ++tile) {
                          if (options.cancel && options.cancel->load(std::memory_order_relaxed))
                            return;
                          w.tile.render = {};
                          w.tile.shade = {};
                          for (EvalStats& e : w.tile.objects) e = {};
                          if (probe_every > 0) probe_tile(tile, w);
                          else render_tile(context, grid, tile, result.film, w.tile, w.shader.get());
                          doubling_sums[static_cast<size_t>(tile)] =
                              w.tile.shade.volume.doubling_sum;
                          add(w.sum, w.tile);
                          progress.tick();
                        }
                      });
  });
  progress.finish();
  result.stats.cancelled = options.cancel && options.cancel->load();

  RenderStats& total = result.stats;
  TileStats tiles;
  tiles.objects = coherent_stats;
  for (const WorkerStats& w : workers) {
    add(tiles, w.sum);
    total.probe += w.probe;
  }
  tiles.shade.volume.doubling_sum = 0;
  for (const double d : doubling_sums) tiles.shade.volume.doubling_sum += d;
  total.per_object = tiles.objects;
  total.primary_rays = tiles.render.primary_rays;
  total.camera_packets = tiles.render.camera_packets;
  total.hits = tiles.render.hits;
  total.misses = tiles.render.misses;
  total.shadow_rays = tiles.shade.shadow_rays;
  total.shadow_packets = tiles.shade.shadow_packets;
  total.reflection_rays = tiles.render.reflection_rays;
  total.singular_normals = tiles.shade.singular_normals;
  total.clamped_radiance = tiles.render.clamped_radiance;
  total.volumes = tiles.shade.volume;
  for (const auto& o : total.per_object) total.eval += o;
  total.threads = arena.max_concurrency();
  total.shadow_pencils = shadows.count();
  total.spans_setup_seconds = std::max(coherent.spans_seconds(), shadows.spans_seconds());
  total.mesh_prototypes = accel.mesh_prototype_count();
  total.embree = accel.uses_embree();
  total.device_seconds = accel.device_seconds();
  total.texture_system = textures != nullptr;
  total.setup_seconds = std::chrono::duration<double>(start - setup_start).count();
  total.seconds = std::chrono::duration<double>(clock::now() - start).count();
  total.cpu_seconds = process_cpu_seconds() - cpu_start;
  return result;
}

}  // namespace zs
