// Camera rays by Embree packets (render/packet) against the same renders one ray at a time: the
// packet path must find the same root per lane, so every film plane is bit-identical — for
// implicit scenes, a mesh beside implicit surfaces, blocks cut by tile and image edges (lanes
// left invalid), several samples per pixel, and any thread count.
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "accel/embree_scene.h"
#include "core/error.h"
#include "roots/restrict.h"
#include "render/camera.h"
#include "render/coherent_camera.h"
#include "render/integrator.h"
#include "render/coherent_shadow.h"
#include "render/packet.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

// Two overlapping polynomial objects on the coherent path (Kummer, a placed torus), a sphere
// by march-bisect (no coherent source), a mirror material (reflection rays). 37×23 pixels in
// tiles of 5: every 8×1 and 4×2 block is cut at a tile edge, so packets run partly invalid.
constexpr const char* kImplicit = R"toml(
[render]
width = 37
height = 23
samples = 3
tile_size = 5
strategy = "sturm"
max_depth = 2
[camera]
eye = [3.2, 2.6, 4.3]
fov = 40
[[light]]
position = [6, 8, 7]
[[light]]
position = [-5, 3, 2]
[material.mirror]
diffuse = [0.2, 0.2, 0.3]
reflect = 0.5
[[object]]
name = "kummer"
surface = "kummer"
[[object]]
name = "torus"
equation = "(x^2 + y^2 + z^2 + 0.3)^2 - 2.8*(x^2 + z^2)"
bounds = { box = [[-1.3, -0.3, -1.3], [1.3, 0.3, 1.3]] }
material = "mirror"
transform = [{ rotate = { axis = [1, 0, 0], angle = 30 } }, { scale = [1.1, 0.9, 1] }, { translate = [0.4, -0.5, 0.2] }]
[[object]]
name = "ball"
equation = "x^2 + y^2 + z^2 - 0.36"
bounds = { sphere = 0.7 }
strategy = { name = "march-bisect", step = 0.01, tolerance = 1e-9 }
transform = [{ translate = [-1.2, 0.9, 0.8] }]
)toml";

/// A mesh (a tilted quad and a floor) in front of, behind and under implicit surfaces.
constexpr const char* kMixed = R"toml(
[render]
width = 30
height = 26
samples = 2
tile_size = 7
max_depth = 1
[camera]
eye = [0.5, 1.5, 5]
target = [0, 0.3, 0]
fov = 45
[[light]]
position = [3, 6, 4]
[material.mirror]
diffuse = [0.1, 0.1, 0.1]
reflect = 0.6
[[object]]
name = "ball"
equation = "x^2 + y^2 + z^2 - 1"
bounds = { sphere = 1.1 }
strategy = "sturm"
material = "mirror"
[[object]]
name = "cushion"
surface = "kummer"
transform = [{ scale = 0.4 }, { translate = [1.4, 0.6, 1.2] }]
[[object]]
mesh = "quad.off"
transform = [{ rotate = { axis = [0, 1, 0], angle = 25 } }, { translate = [-0.7, 0.2, 1.4] }]
[[object]]
mesh = "floor.off"
transform = [{ translate = [0, -1.05, 0] }]
)toml";

/// Shadows every way round under three lights (two points, one directional): an implicit ball
/// over a mesh floor, a mesh quad over an implicit cushion (textured), implicits on implicits, a
/// mirror torus (reflection rays), a fog slab (shadow-ray transmittance) and an environment.
constexpr const char* kShadows = R"toml(
[render]
width = 33
height = 27
samples = 2
tile_size = 6
max_depth = 1
[camera]
eye = [1.0, 3.2, 5.5]
target = [0, 0, 0]
fov = 50
[environment]
color = [0.2, 0.3, 0.4]
[[light]]
position = [2, 5, 3]
[[light]]
position = [-3, 4, 1]
intensity = 0.6
[[light]]
direction = [0.3, -1, -0.4]
intensity = 0.5
[material.checker]
diffuse = { texture = "checker.ppm", mapping = "triplanar", scale = 2 }
[material.mirror]
diffuse = [0.1, 0.1, 0.1]
reflect = 0.5
[[object]]
name = "ball"
equation = "x^2 + y^2 + z^2 - 0.25"
bounds = { sphere = 0.6 }
strategy = "sturm"
transform = [{ translate = [0.6, 0.2, 0.3] }]
[[object]]
name = "cushion"
surface = "kummer"
material = "checker"
transform = [{ scale = 0.3 }, { translate = [-1.0, 0.1, 0.4] }]
[[object]]
name = "torus"
equation = "(x^2 + y^2 + z^2 + 0.05)^2 - 0.8*(x^2 + z^2)"
bounds = { box = [[-0.9, -0.2, -0.9], [0.9, 0.2, 0.9]] }
strategy = "sturm"
material = "mirror"
transform = [{ translate = [0.3, -0.25, -1.2] }]
[[object]]
mesh = "quad.off"
transform = [{ rotate = { axis = [1, 0, 0], angle = 90 } }, { translate = [-1.0, 1.4, 0.4] }]
[[object]]
mesh = "floor.off"
transform = [{ translate = [0, -0.5, 0] }]
[[volume]]
density = "1"
bounds = { box = [[1.2, 0.8, -1], [2.2, 1.2, 2]] }
transfer = [{ density = 1, color = [0.5, 0.5, 0.5], opacity = 0.7 }]
step = 0.05
)toml";

/// One implicit surface alone, and meshes alone (whose shadow packets Embree traces coherent,
/// EmbreeScene::occluded_packet).
constexpr const char* kAlone = R"toml(
[render]
width = 31
height = 21
samples = 2
tile_size = 8
[camera]
eye = [3.0, 3.5, 5.0]
fov = 45
[[light]]
position = [4, 6, 2]
[[light]]
direction = [-0.4, -1, -0.2]
intensity = 0.7
[[object]]
name = "kummer"
surface = "kummer"
)toml";
constexpr const char* kMeshesAlone = R"toml(
[render]
width = 29
height = 23
samples = 2
tile_size = 8
[camera]
eye = [0.5, 3.5, 5]
target = [-0.5, 0, 0]
fov = 50
[[light]]
position = [2, 5, 3]
[[light]]
direction = [0.3, -1, -0.4]
intensity = 0.5
[[object]]
mesh = "quad.off"
transform = [{ rotate = { axis = [1, 0, 0], angle = 90 } }, { translate = [-1.0, 1.4, 0.4] }]
[[object]]
mesh = "floor.off"
transform = [{ translate = [0, -0.5, 0] }]
)toml";

struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("zeroset_packet_" + std::to_string(getpid()));
  Scratch() {
    fs::create_directories(dir);
    std::ofstream(dir / "quad.off") << "OFF\n4 1 0\n-0.6 -0.6 0\n0.6 -0.6 0\n0.6 0.6 0\n-0.6 0.6 0\n4 0 1 2 3\n";
    std::ofstream(dir / "floor.off") << "OFF\n4 2 0\n-4 0 4\n4 0 4\n4 0 -4\n-4 0 -4\n3 0 1 2\n3 0 2 3\n";
    std::ofstream(dir / "checker.ppm") << "P3\n2 2\n255\n250 40 40  40 40 250\n40 250 40  250 250 40\n";
  }
  ~Scratch() { fs::remove_all(dir); }
  Scene scene(const char* text) const {
    return build_scene(parse_scene_text(text, (dir / "scene.toml").string()));
  }
};

RenderResult render_with(const Scene& scene, PacketShape shape, int threads,
                         bool packet_shadows = true, FilmPlanes planes = FilmPlanes::all()) {
  RenderOptions options;
  options.threads = threads;
  options.packets = shape;
  options.packet_shadows = packet_shadows ? PacketShading::on : PacketShading::off;
  options.planes = planes;
  return render(scene, options);
}

/// The Sturm strategy's root hint (the previous ray's root, render/coherent_camera) makes a
/// root's last bits depend on the order rays are traced in, which a packet shape changes; the
/// bit-for-bit comparisons run without it, RootHintsKeepTheHits with it.
struct NoRootHints {
  NoRootHints() { setenv("ZS_ROOT_HINTS", "0", 1); }
  ~NoRootHints() { unsetenv("ZS_ROOT_HINTS"); }
};

bool same_bits(float a, float b) { return std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b); }

/// Pixels where any plane (colour, alpha, depth, normal, work) differs in any bit.
int differing_pixels(const Film& a, const Film& b) {
  int n = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      bool same = true;
      for (int c = 0; c < 4; ++c) same = same && same_bits(a.rgba(x, y)[c], b.rgba(x, y)[c]);
      for (int c = 0; c < 3; ++c) same = same && same_bits(a.normal(x, y)[c], b.normal(x, y)[c]);
      same = same && same_bits(a.depth(x, y), b.depth(x, y)) &&
             same_bits(a.evals(x, y), b.evals(x, y)) &&
             same_bits(a.unresolved(x, y), b.unresolved(x, y));
      if (!same) ++n;
    }
  return n;
}

void expect_same_render(const RenderResult& single, const RenderResult& packets,
                        const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(differing_pixels(single.film, packets.film), 0);
  EXPECT_EQ(packets.stats.primary_rays, single.stats.primary_rays);
  EXPECT_EQ(packets.stats.hits, single.stats.hits);
  EXPECT_EQ(packets.stats.shadow_rays, single.stats.shadow_rays);
  EXPECT_EQ(packets.stats.reflection_rays, single.stats.reflection_rays);
  EXPECT_EQ(packets.stats.eval.coherent, single.stats.eval.coherent);
  EXPECT_EQ(packets.stats.eval.evals, single.stats.eval.evals);
  EXPECT_EQ(packets.stats.eval.gradient_evals, single.stats.eval.gradient_evals);
  EXPECT_EQ(packets.stats.eval.steps, single.stats.eval.steps);
  EXPECT_EQ(packets.stats.eval.shadow_restrictions, single.stats.eval.shadow_restrictions);
  EXPECT_EQ(packets.stats.singular_normals, single.stats.singular_normals);
  EXPECT_EQ(packets.stats.volumes.shadow_samples, single.stats.volumes.shadow_samples);
  EXPECT_GT(packets.stats.camera_packets, 0u);
}

const PacketShape kShapes[] = {{8, 1}, {4, 2}, {2, 2}, {1, 8}, {2, 1}};

TEST(Packets, ImplicitScenesMatchSingleRays) {
  const NoRootHints no_hints;
  Scratch s;
  const Scene scene = s.scene(kImplicit);
  const RenderResult single = render_with(scene, {}, 2);
  EXPECT_EQ(single.stats.camera_packets, 0u);
  // Not a trivial picture: many hits, coherent restrictions taken, mirror rays traced.
  EXPECT_GT(single.stats.hits, 37u * 23u);
  EXPECT_GT(single.stats.eval.coherent, 1000u);
  EXPECT_GT(single.stats.reflection_rays, 50u);
  for (const PacketShape& shape : kShapes)
    for (int threads : {1, 2})
      expect_same_render(single, render_with(scene, shape, threads),
                         std::to_string(shape.width) + "x" + std::to_string(shape.height) + ", " +
                             std::to_string(threads) + " threads");
}

TEST(Packets, MeshBesideImplicitsMatchesSingleRays) {
  const NoRootHints no_hints;
  Scratch s;
  const Scene scene = s.scene(kMixed);
  const RenderResult single = render_with(scene, {}, 2);
  EXPECT_GT(single.stats.hits, 30u * 26u);
  for (const PacketShape& shape : kShapes)
    expect_same_render(single, render_with(scene, shape, 2),
                       std::to_string(shape.width) + "x" + std::to_string(shape.height));
}

TEST(Packets, EnvironmentSwitch) {
  const NoRootHints no_hints;
  Scratch s;
  const Scene scene = s.scene(kImplicit);
  setenv("ZS_PACKETS", "0", 1);
  const RenderResult off = render_with(scene, {8, 1}, 2);
  setenv("ZS_PACKETS", "4x2", 1);
  const RenderResult on = render_with(scene, {}, 2);
  setenv("ZS_PACKETS", "3x2", 1);
  EXPECT_THROW(render_with(scene, {8, 1}, 2), Error);
  setenv("ZS_PACKETS", "8", 1);
  EXPECT_THROW(render_with(scene, {8, 1}, 2), Error);
  unsetenv("ZS_PACKETS");
  // A shape given in code is checked as strictly: more lanes than a packet holds, or none.
  for (PacketShape bad : {PacketShape{16, 1}, PacketShape{4, 4}, PacketShape{-1, -8}, PacketShape{3, 1}})
    EXPECT_THROW(render_with(scene, bad, 2), Error) << bad.width << "x" << bad.height;
  EXPECT_EQ(off.stats.camera_packets, 0u);
  // 4×2 blocks in 5×5 tiles of a 37×23 image, 3 samples each: 7 full tile columns of ⌈5/4⌉
  // blocks and one 2 wide of 1; 4 full tile rows of ⌈5/2⌉ blocks and one 3 high of 2.
  const uint64_t columns = 7 * 2 + 1, rows = 4 * 3 + 2;
  EXPECT_EQ(on.stats.camera_packets, columns * rows * 3);
  EXPECT_EQ(differing_pixels(off.film, on.film), 0);
}

/// With root hints, each packet shape traces a tile in its own order, so a hinted root may
/// end in other bits than the single-ray one — but every hit is the same and lies within the
/// strategy's tolerance of it (colour then differs by far less than an 8-bit step); each shape
/// alone stays bit-identical on any thread count.
TEST(Packets, RootHintsKeepTheHits) {
  Scratch s;
  const Scene scene = s.scene(kImplicit);
  const RenderResult single = render_with(scene, {}, 2);
  for (const PacketShape& shape : kShapes) {
    SCOPED_TRACE(std::to_string(shape.width) + "x" + std::to_string(shape.height));
    const RenderResult one = render_with(scene, shape, 1), two = render_with(scene, shape, 2);
    EXPECT_EQ(differing_pixels(one.film, two.film), 0);
    EXPECT_EQ(two.stats.hits, single.stats.hits);
    double worst_depth = 0, worst_colour = 0;
    for (int y = 0; y < single.film.height(); ++y)
      for (int x = 0; x < single.film.width(); ++x) {
        const float a = single.film.depth(x, y), b = two.film.depth(x, y);
        ASSERT_EQ(std::isinf(a), std::isinf(b)) << x << ", " << y;
        if (!std::isinf(a)) worst_depth = std::max(worst_depth, std::abs(double(a) - b));
        for (int c = 0; c < 4; ++c)
          worst_colour = std::max(worst_colour, std::abs(double(single.film.rgba(x, y)[c]) -
                                                         two.film.rgba(x, y)[c]));
      }
    EXPECT_LE(worst_depth, 1e-6);  // the strategy's tolerance is ~1e-8 of the bounds here
    EXPECT_LE(worst_colour, 1e-4);
  }
}

/// A packet's lanes share one row cache per object: each lane's source must still restrict its
/// own ray, however the lanes' rows collide in or overflow the cache.
TEST(Packets, CoherentTileLanesKeepTheirOwnRows) {
  Scratch s;
  const Scene scene = s.scene(kImplicit);
  const Camera camera(scene.desc.camera, scene.desc.render.width, scene.desc.render.height);
  ObjectStats stats(scene.objects.size());
  const CoherentCamera coherent(scene, camera, stats);
  ASSERT_FALSE(coherent.empty());
  CoherentCamera::Tile tile(coherent, max_packet_width);
  std::mt19937 random(3);
  std::uniform_int_distribution<int> column(0, 36), row(0, 22), distinct_rows(1, max_packet_width);
  int compared = 0;
  for (int round = 0; round < 200; ++round) {
    // Between 1 and 8 distinct rows among the lanes: from all lanes on one row to a packet
    // that alone fills the cache.
    std::vector<double> rows(static_cast<size_t>(distinct_rows(random)));
    for (double& r : rows) r = row(random) + (round % 3 + 0.5) / 3;
    double px[max_packet_width], py[max_packet_width];
    const PolynomialSource* const* sources[max_packet_width];
    for (int lane = 0; lane < max_packet_width; ++lane) {
      px[lane] = column(random) + 0.25;
      py[lane] = rows[static_cast<size_t>(lane) % rows.size()];
      sources[lane] = tile.sources(px[lane], py[lane], lane);
    }
    for (int lane = 0; lane < max_packet_width; ++lane)
      for (size_t o = 0; o < scene.objects.size(); ++o) {
        if (!sources[lane][o]) continue;
        CoherentCamera::Tile fresh(coherent);
        const PolynomialSource* want = fresh.sources(px[lane], py[lane])[o];
        ASSERT_NE(want, nullptr);
        RayQuery q;
        q.t0 = 0.5;
        q.t1 = 3.5;
        q.t_offset = 4;
        RayPolynomial got_p, want_p;
        const bool got_ok = sources[lane][o]->restrict(q, got_p);
        ASSERT_EQ(got_ok, want->restrict(q, want_p));
        if (!got_ok) continue;
        ++compared;
        EXPECT_EQ(got_p.degree, want_p.degree);
        EXPECT_EQ(got_p.c, want_p.c) << "lane " << lane << " object " << o;
      }
  }
  EXPECT_GT(compared, 1000);
}

/// EmbreeScene::intersect_packet against intersect ray by ray, for rays from anywhere (not a
/// camera's): every field of every lane's hit, for each packet width and lane count.
TEST(Packets, IntersectPacketMatchesIntersect) {
  Scratch s;
  const Scene scene = s.scene(kMixed);
  std::vector<const ImplicitObject*> objects;
  for (const auto& o : scene.objects) objects.push_back(o.get());
  std::vector<MeshInstance> meshes;
  for (const auto& m : scene.meshes) meshes.push_back({m.mesh.get(), m.world_from_object});
  const EmbreeScene accel(objects, meshes, scene.desc.camera.eye);
  set_embree_thread_state();
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  int hits = 0, mesh_hits = 0, rays = 0;
  for (int width : {4, 8})
    for (int count = 1; count <= width; ++count)
      for (int round = 0; round < 40; ++round) {
        PacketRay packet[max_packet_width];
        for (int i = 0; i < count; ++i) {
          packet[i].origin = glm::dvec3(3 * unit(random), 2 + unit(random), 4 + unit(random));
          const glm::dvec3 target(1.5 * unit(random), 0.5 * unit(random), 1.5 * unit(random));
          packet[i].direction = glm::normalize(target - packet[i].origin);
        }
        ObjectStats packet_stats(objects.size()), single_stats(objects.size());
        std::optional<SceneHit> got[max_packet_width];
        accel.intersect_packet(packet, count, width, 0, 1e30, packet_stats, 0, got);
        for (int i = 0; i < count; ++i) {
          SCOPED_TRACE("width " + std::to_string(width) + ", lane " + std::to_string(i));
          ++rays;
          const auto want = accel.intersect(packet[i].origin, packet[i].direction, 0, 1e30,
                                            single_stats);
          ASSERT_EQ(got[i].has_value(), want.has_value());
          if (!want) continue;
          ++hits;
          if (want->kind == SceneHit::Kind::mesh) ++mesh_hits;
          EXPECT_EQ(got[i]->kind, want->kind);
          EXPECT_EQ(got[i]->object, want->object);
          EXPECT_EQ(got[i]->root.t, want->root.t);
          EXPECT_EQ(got[i]->root.t_err, want->root.t_err);
          EXPECT_EQ(got[i]->triangle, want->triangle);
          EXPECT_EQ(got[i]->u, want->u);
          EXPECT_EQ(got[i]->v, want->v);
          EXPECT_EQ(got[i]->origin, want->origin);
          EXPECT_EQ(got[i]->direction, want->direction);
        }
      }
  EXPECT_GT(hits, rays / 3);
  EXPECT_GT(mesh_hits, rays / 10);
  EXPECT_LT(mesh_hits, hits);
  EXPECT_THROW(
      {
        ObjectStats stats(objects.size());
        PacketRay packet[max_packet_width];
        std::optional<SceneHit> got[max_packet_width];
        accel.intersect_packet(packet, 5, 4, 0, 1, stats, 0, got);
      },
      Error);
}

/// Packets shaded together (render/packet_shade, shadow rays by rtcOccluded4/8) and lane by
/// lane (ZS_PACKET_SHADOWS=0's path) against single rays: every film plane bit-identical, with
/// and without the per-pixel work planes (without them, a packet's hits on one object find
/// their surface points together), on any thread count.
TEST(Packets, PacketShadowsMatchSingleRays) {
  const NoRootHints no_hints;
  Scratch s;
  FilmPlanes no_work = FilmPlanes::all();
  no_work.evals = no_work.unresolved = false;
  for (const char* text : {kShadows, kMixed, kImplicit, kAlone, kMeshesAlone}) {
    const Scene scene = s.scene(text);
    for (const FilmPlanes& planes : {FilmPlanes::all(), no_work}) {
      const RenderResult single = render_with(scene, {}, 2, true, planes);
      EXPECT_GT(single.stats.shadow_rays, single.stats.hits / 2);
      for (bool packet_shadows : {true, false})
        for (const PacketShape& shape : kShapes)
          for (int threads : {1, 2})
            expect_same_render(single, render_with(scene, shape, threads, packet_shadows, planes),
                               std::to_string(shape.width) + "x" + std::to_string(shape.height) +
                                   (packet_shadows ? " packet shadows, " : " lane by lane, ") +
                                   std::to_string(threads) + " threads, work planes " +
                                   std::to_string(planes.evals));
    }
  }
  // kShadows is not a trivial picture: three lights' shadow rays, through fog, mirror rays.
  const RenderResult single = render_with(s.scene(kShadows), {}, 2);
  EXPECT_GT(single.stats.shadow_rays, 2 * single.stats.hits);
  EXPECT_GT(single.stats.reflection_rays, 10u);
  EXPECT_GT(single.stats.volumes.shadow_samples, 100u);
  EXPECT_GT(single.stats.shadow_pencils, 0);
}

TEST(Packets, PacketShadowsSwitch) {
  Scratch s;
  const Scene scene = s.scene(kShadows);
  setenv("ZS_PACKET_SHADOWS", "yes", 1);
  EXPECT_THROW(render_with(scene, {8, 1}, 2), Error);
  setenv("ZS_PACKET_SHADOWS", "0", 1);
  const RenderResult off = render_with(scene, {8, 1}, 2, true);
  setenv("ZS_PACKET_SHADOWS", "1", 1);
  const RenderResult on = render_with(scene, {8, 1}, 2, false);
  unsetenv("ZS_PACKET_SHADOWS");
  EXPECT_EQ(differing_pixels(off.film, on.film), 0);
  EXPECT_EQ(off.stats.shadow_rays, on.stats.shadow_rays);
  EXPECT_EQ(off.stats.shadow_packets, 0u);
  // At most one packet per light and camera packet, and fewer rays than lanes could carry.
  EXPECT_GT(on.stats.shadow_packets, 0u);
  EXPECT_LE(on.stats.shadow_packets, on.stats.camera_packets * scene.lights.size());
  EXPECT_LT(on.stats.shadow_packets * 2, on.stats.shadow_rays);
  // Automatic: by packets only without implicit objects.
  RenderOptions options;
  options.threads = 2;
  EXPECT_EQ(render(scene, options).stats.shadow_packets, 0u);
  EXPECT_GT(render(s.scene(kMeshesAlone), options).stats.shadow_packets, 0u);
  options.packets = {};
  EXPECT_EQ(render(s.scene(kMeshesAlone), options).stats.shadow_packets, 0u);
}

bool same_work(const EvalStats& a, const EvalStats& b) {
  return a.evals == b.evals && a.gradient_evals == b.gradient_evals && a.steps == b.steps &&
         a.refine_iterations == b.refine_iterations && a.brackets == b.brackets &&
         a.unresolved == b.unresolved && a.coherent == b.coherent &&
         a.shadow_restrictions == b.shadow_restrictions && a.shadow_fallbacks == b.shadow_fallbacks;
}

/// Whether the segment o + t·d, t in (0, t_max), passes through the sphere |p − c| < r with a
/// margin of `margin` (so rounding cannot decide it).
bool segment_in_sphere(const glm::dvec3& o, const glm::dvec3& d, double t_max,
                       const glm::dvec3& c, double r, double margin) {
  const double t = std::clamp(glm::dot(c - o, d) / glm::dot(d, d), 0.0, t_max);
  return glm::length(o + t * d - c) < r - margin && t > margin && t < t_max - margin;
}

/// EmbreeScene::occluded_packet against occluded ray by ray, at every lane count of both packet
/// widths: shadow rays from the floor toward each light (the lights' line pencils as sources,
/// the t range ending at a point light) and rays from anywhere over random t ranges without
/// sources; the same answer and, per lane, the same work. Rays the ball or the quad block by
/// closed form must come out blocked, and some rays must pass. Over kShadows' whole scene, the
/// ball alone and the meshes alone (the one case traced coherent).
enum class Occluders { all, ball, meshes };

void check_occluded_packet(Occluders which) {
  Scratch s;
  const Scene scene = s.scene(kShadows);
  std::vector<const ImplicitObject*> objects;
  if (which == Occluders::all)
    for (const auto& o : scene.objects) objects.push_back(o.get());
  if (which == Occluders::ball) objects.push_back(scene.objects[0].get());  // the ball
  std::vector<MeshInstance> meshes;
  if (which != Occluders::ball)
    for (const auto& m : scene.meshes) meshes.push_back({m.mesh.get(), m.world_from_object});
  const EmbreeScene accel(objects, meshes, scene.desc.camera.eye);
  ObjectStats pencil_stats(scene.objects.size());
  const CoherentShadows shadows(scene, pencil_stats);
  ASSERT_GT(shadows.count(), 0);
  set_embree_thread_state();
  std::mt19937 random(11);
  std::uniform_real_distribution<double> unit(-1, 1);
  const glm::dvec3 ball(0.6, 0.2, 0.3);
  int rays = 0, blocked_rays = 0, by_ball = 0, by_quad = 0, with_sources = 0;
  for (int width : {4, 8})
    for (int count = 1; count <= width; ++count)
      for (int round = 0; round < 60; ++round) {
        OcclusionRay packet[max_packet_width];
        ObjectStats lane_stats[max_packet_width];
        int light_of[max_packet_width];
        const bool own_counters = round % 2 == 1;
        for (int i = 0; i < count; ++i) {
          OcclusionRay& r = packet[i];
          light_of[i] = (round + i) % 4;  // 3: no light, a ray from anywhere
          if (light_of[i] < 3) {
            const Light& light = scene.lights[static_cast<size_t>(light_of[i])];
            r.origin = glm::dvec3(2 * unit(random), -0.5 + 1e-4, 1.5 * unit(random));
            if (light.directional) {
              r.direction = -light.direction;
              r.t_max = std::numeric_limits<double>::infinity();
            } else {
              r.direction = glm::normalize(light.position - r.origin);
              r.t_max = glm::length(light.position - r.origin);
            }
            r.t_min = 0;
            r.sources = shadows.sources(static_cast<size_t>(light_of[i]));
            if (r.sources) ++with_sources;
          } else {
            r.origin = glm::dvec3(3 * unit(random), 1 + 2 * unit(random), 3 * unit(random));
            r.direction = glm::normalize(glm::dvec3(unit(random), unit(random), unit(random)));
            r.t_min = 0.5 + 0.5 * unit(random);
            r.t_max = r.t_min + 2 + 2 * unit(random);
            r.sources = nullptr;
          }
          lane_stats[i].assign(objects.size(), EvalStats{});
          r.object_stats = own_counters ? lane_stats[i].data() : nullptr;
        }
        ObjectStats packet_stats(objects.size()), single_stats(objects.size());
        bool got[max_packet_width];
        accel.occluded_packet(packet, count, width, packet_stats, got);
        for (int i = 0; i < count; ++i) {
          SCOPED_TRACE("width " + std::to_string(width) + ", " + std::to_string(count) +
                       " lanes, lane " + std::to_string(i));
          const OcclusionRay& r = packet[i];
          ++rays;
          ObjectStats one(objects.size());
          const bool want = accel.occluded(r.origin, r.direction, r.t_min, r.t_max, one, r.sources);
          EXPECT_EQ(got[i], want);
          blocked_rays += want;
          for (size_t o = 0; o < objects.size(); ++o) {
            if (own_counters) {
              EXPECT_TRUE(same_work(lane_stats[i][o], one[o])) << "object " << o;
            }
            single_stats[o] += one[o];
          }
          if (light_of[i] == 3) continue;
          const double t_end = std::min(r.t_max, 100.0);
          if (which != Occluders::meshes &&
              segment_in_sphere(r.origin, r.direction, t_end, ball, 0.5, 1e-3)) {
            ++by_ball;
            EXPECT_TRUE(got[i]) << "the ball blocks it";
          }
          // The quad: y = 1.4, x in [-1.6, -0.4], z in [-0.2, 1.0] (rotated flat).
          const double t = (1.4 - r.origin.y) / r.direction.y;
          const glm::dvec3 q = r.origin + t * r.direction;
          if (which != Occluders::ball && t > 0 && t < r.t_max && std::abs(q.x + 1.0) < 0.59 &&
              std::abs(q.z - 0.4) < 0.59) {
            ++by_quad;
            EXPECT_TRUE(got[i]) << "the quad blocks it";
          }
        }
        if (own_counters) continue;
        for (size_t o = 0; o < objects.size(); ++o) {
          EXPECT_TRUE(same_work(packet_stats[o], single_stats[o])) << "object " << o;
        }
      }
  if (which != Occluders::meshes) {
    EXPECT_GT(by_ball, 20);
  }
  if (which != Occluders::ball) {
    EXPECT_GT(by_quad, 20);
  }
  EXPECT_GT(with_sources, rays / 4);
  EXPECT_GT(blocked_rays, rays / 20);
  EXPECT_LT(blocked_rays, rays * 9 / 10);
  EXPECT_THROW(
      {
        ObjectStats stats(objects.size());
        OcclusionRay packet[max_packet_width];
        bool got[max_packet_width];
        accel.occluded_packet(packet, 9, 8, stats, got);
      },
      Error);
}

TEST(Packets, OccludedPacketMatchesOccluded) {
  for (Occluders which : {Occluders::all, Occluders::ball, Occluders::meshes}) {
    SCOPED_TRACE("occluders " + std::to_string(static_cast<int>(which)));
    check_occluded_packet(which);
  }
}

}  // namespace
}  // namespace zs
