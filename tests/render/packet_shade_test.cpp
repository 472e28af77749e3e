// Camera packets shaded together (render/packet_shade: surface points per object, each light's
// shadow rays as one rtcOccluded4/8) against the same renders lane by lane and one ray at a
// time, bit for bit; EmbreeScene::occluded_packet against occluded lane by lane.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "render/coherent_shadow.h"
#include "packet_fixtures.h"

namespace zs {
namespace {

using namespace packet_testing;

/// Packets shaded together (render/packet_shade, shadow rays by rtcOccluded4/8) and lane by
/// lane (packet_shadows=off's path) against single rays: every film plane bit-identical, with
/// and without the per-pixel work planes (without them, a packet's hits on one object find
/// their surface points together), on any thread count.
TEST(Packets, PacketShadowsMatchSingleRays) {
  Scratch s;
  FilmPlanes no_work = FilmPlanes::all();
  no_work.evals = no_work.unresolved = no_work.steps = false;
  for (const char* text : {kShadows, kMixed, kImplicit, kAlone, kMeshesAlone}) {
    const Scene scene = s.scene(text);
    for (const FilmPlanes& planes : {FilmPlanes::all(), no_work}) {
      const RenderResult single = render_with(scene, Hints::off, {}, 2, true, planes);
      EXPECT_GT(single.stats.shadow_rays, single.stats.hits / 2);
      for (bool packet_shadows : {true, false})
        for (const PacketShape& shape : kShapes)
          for (int threads : {1, 2})
            expect_same_render(single, render_with(scene, Hints::off, shape, threads, packet_shadows, planes),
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

/// A packet shader is reused packet after packet (and, per worker thread, tile after tile), so
/// a lane that held a coloured mesh's hit before must not tint an implicit hit now: the
/// implicit point written in place forgets the mesh's colour and uv (render/phong).
TEST(Packets, AReusedLaneForgetsTheMeshItHeldBefore) {
  Scratch s;
  std::ofstream(s.dir / "red.off") << "OFF\n4 1 0\n-0.7 -0.9 0\n0.7 -0.9 0\n0.7 0.9 0\n-0.7 0.9 0\n"
                                      "4 0 1 2 3 255 0 0\n";
  const Scene scene = s.scene(R"toml(
[render]
width = 48
height = 20
samples = 1
tile_size = 16
[camera]
eye = [0, 0, 5]
target = [0, 0, 0]
fov = 30
[material.plain]
diffuse = [0.2, 0.6, 0.3]
specular = [0, 0, 0]
[[object]]
name = "ball"
equation = "x^2 + y^2 + z^2 - 0.64"
bounds = { sphere = 0.9 }
strategy = "sturm"
material = "plain"
transform = [{ translate = [0.55, 0, 0] }]
[[object]]
mesh = "red.off"
material = "plain"
transform = [{ translate = [-0.6, 0, 0.3] }]
)toml");
  const RenderResult single = render_with(scene, Hints::off, {}, 1, true);
  // Both kinds in the picture, side by side along the packets' rows: red mesh pixels (the
  // face colour times the diffuse colour, and the ambient that follows it, leave no green)
  // and untinted sphere pixels (green from the diffuse colour; no specular anywhere).
  int red = 0, untinted = 0;
  for (int y = 0; y < single.film.height(); ++y)
    for (int x = 0; x < single.film.width(); ++x) {
      const auto& c = single.film.rgba(x, y);
      if (c[3] == 0) continue;
      if (c[1] == 0 && c[2] == 0 && c[0] > 0) ++red;
      else if (c[1] > 0) ++untinted;
    }
  EXPECT_GT(red, 40);
  EXPECT_GT(untinted, 40);
  for (const PacketShape& shape : kShapes)
    for (int threads : {1, 2})
      expect_same_render(single, render_with(scene, Hints::off, shape, threads, true),
                         std::to_string(shape.width) + "x" + std::to_string(shape.height) + ", " +
                             std::to_string(threads) + " threads");
}

TEST(Packets, PacketShadowsSwitch) {
  Scratch s;
  const Scene scene = s.scene(kShadows);
  const RenderResult off = render_with(scene, {8, 1}, 2, false);
  const RenderResult on = render_with(scene, {8, 1}, 2, true);
  EXPECT_EQ(differing_pixels(off.film, on.film), 0);
  EXPECT_EQ(off.stats.shadow_rays, on.stats.shadow_rays);
  EXPECT_EQ(off.stats.shadow_packets, 0u);
  // At most one packet per light and camera packet, and fewer rays than lanes could carry.
  EXPECT_GT(on.stats.shadow_packets, 0u);
  EXPECT_LE(on.stats.shadow_packets, on.stats.camera_packets * scene.lights.size());
  EXPECT_LT(on.stats.shadow_packets * 2, on.stats.shadow_rays);
  // Automatic: by packets in every scene; off, or without camera packets, never.
  RenderOptions options;
  options.threads = 2;
  EXPECT_GT(render(scene, options).stats.shadow_packets, 0u);
  EXPECT_GT(render(s.scene(kMeshesAlone), options).stats.shadow_packets, 0u);
  options.packet_shadows = PacketShading::off;
  EXPECT_EQ(render(scene, options).stats.shadow_packets, 0u);
  options.packet_shadows = PacketShading::automatic;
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

void check_occluded_packet(Occluders which, Traversal traversal) {
  Scratch s;
  const Scene scene = s.scene(kShadows);
  std::vector<const ImplicitObject*> objects;
  if (which == Occluders::all)
    for (const auto& o : scene.objects) objects.push_back(o.get());
  if (which == Occluders::ball) objects.push_back(scene.objects[0].get());  // the ball
  std::vector<MeshInstance> meshes;
  if (which != Occluders::ball)
    for (const auto& m : scene.meshes) meshes.push_back({m.mesh.get(), m.world_from_object});
  const EmbreeScene accel(objects, meshes, scene.desc.camera.eye, traversal);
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
    check_occluded_packet(which, Traversal::automatic);
  }
  // Above, the implicit objects stay outside Embree (Embree holds the meshes alone, and no
  // scene at all for the ball); here they are its user geometry.
  for (Occluders which : {Occluders::all, Occluders::ball}) {
    SCOPED_TRACE("through Embree, occluders " + std::to_string(static_cast<int>(which)));
    check_occluded_packet(which, Traversal::embree);
  }
}

}  // namespace
}  // namespace zs
