// Camera rays by Embree packets (render/packet) against the same renders one ray at a time: the
// packet path must find the same root per lane, so every film plane is bit-identical — for
// implicit scenes, a mesh beside implicit surfaces, blocks cut by tile and image edges (lanes
// left invalid), several samples per pixel, and any thread count.
#include <map>
#include <random>

#include <gtest/gtest.h>

#include "packet_fixtures.h"

namespace zs {
namespace {

using namespace packet_testing;

/// Both ways of tracing an implicit scene: without Embree (accel/object_list, the default for a
/// scene without meshes) and through Embree's user geometry.
TEST(Packets, ImplicitScenesMatchSingleRays) {
  Scratch s;
  const Scene scene = s.scene(kImplicit);
  for (Traversal traversal : {Traversal::automatic, Traversal::embree}) {
    SCOPED_TRACE(traversal == Traversal::embree ? "embree" : "direct");
    const RenderResult single = render_with(scene, Hints::off, {}, 2, true, FilmPlanes::all(), traversal);
    EXPECT_EQ(single.stats.camera_packets, 0u);
    EXPECT_EQ(single.stats.embree, traversal == Traversal::embree);
    // Not a trivial picture: many hits, coherent restrictions taken, mirror rays traced.
    EXPECT_GT(single.stats.hits, 37u * 23u);
    EXPECT_GT(single.stats.eval.coherent, 1000u);
    EXPECT_GT(single.stats.reflection_rays, 50u);
    for (const PacketShape& shape : kShapes)
      for (int threads : {1, 2})
        expect_same_render(single,
                           render_with(scene, Hints::off, shape, threads, true, FilmPlanes::all(), traversal),
                           std::to_string(shape.width) + "x" + std::to_string(shape.height) +
                               ", " + std::to_string(threads) + " threads");
  }
}

/// The two traversals find the same surfaces: every pixel's coverage and colour agree, depth to
/// the strategies' tolerance (the objects are searched in another order, each on the t range
/// left so far, so a root's last bits may differ where boxes overlap). Implicit surfaces alone
/// (no Embree at all on the direct side) and beside meshes (Embree for the meshes alone).
void expect_same_surfaces(const char* scene_text, int min_hit_pixels) {
  Scratch s;
  const Scene scene = s.scene(scene_text);
  const RenderResult direct = render_with(scene, Hints::off, {8, 1}, 2);
  const RenderResult embree =
      render_with(scene, Hints::off, {8, 1}, 2, true, FilmPlanes::all(), Traversal::embree);
  ASSERT_EQ(direct.stats.embree, !scene.meshes.empty());
  ASSERT_TRUE(embree.stats.embree);
  EXPECT_EQ(direct.stats.hits, embree.stats.hits);
  EXPECT_EQ(direct.stats.shadow_rays, embree.stats.shadow_rays);
  EXPECT_EQ(direct.stats.reflection_rays, embree.stats.reflection_rays);
  int compared = 0;
  for (int y = 0; y < direct.film.height(); ++y)
    for (int x = 0; x < direct.film.width(); ++x) {
      const auto a = direct.film.rgba(x, y), b = embree.film.rgba(x, y);
      EXPECT_EQ(a[3], b[3]) << x << "," << y;
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], 1e-5) << x << "," << y;
      const float da = direct.film.depth(x, y), db = embree.film.depth(x, y);
      if (std::isinf(da) || std::isinf(db)) {
        EXPECT_EQ(da, db) << x << "," << y;
        continue;
      }
      EXPECT_NEAR(da, db, 1e-6 * da) << x << "," << y;
      ++compared;
    }
  EXPECT_GT(compared, min_hit_pixels);
}

TEST(Packets, DirectTraversalMatchesEmbree) {
  expect_same_surfaces(kImplicit, 300);  // of 851 pixels: all three objects in view
}

TEST(Packets, DirectTraversalBesideMeshesMatchesEmbree) {
  expect_same_surfaces(kMixed, 450);  // of 780 pixels: 486 hit the floor, quad or surfaces
}

TEST(Packets, MeshBesideImplicitsMatchesSingleRays) {
  Scratch s;
  const Scene scene = s.scene(kMixed);
  for (Traversal traversal : {Traversal::automatic, Traversal::embree}) {
    SCOPED_TRACE(traversal == Traversal::embree ? "embree" : "direct");
    const RenderResult single =
        render_with(scene, Hints::off, {}, 2, true, FilmPlanes::all(), traversal);
    EXPECT_GT(single.stats.hits, 30u * 26u);
    for (const PacketShape& shape : kShapes)
      expect_same_render(single,
                         render_with(scene, Hints::off, shape, 2, true, FilmPlanes::all(), traversal),
                         std::to_string(shape.width) + "x" + std::to_string(shape.height));
  }
}

TEST(Packets, ShapeSwitch) {
  Scratch s;
  const Scene scene = s.scene(kImplicit);
  const RenderResult off = render_with(scene, Hints::off, {}, 2);
  const RenderResult on = render_with(scene, Hints::off, {4, 2}, 2);
  // A shape the packet cannot hold is refused (the spelling is app/tuning's: tests/app):
  // more lanes than a packet holds, or none.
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

/// The implicit scene's coherent camera, whose tiles the two tests below drive; `query()` the
/// one span they restrict each lane's source to.
class CoherentTiles : public testing::Test {
 protected:
  void SetUp() override { ASSERT_FALSE(coherent.empty()); }
  static RayQuery query() {
    RayQuery q;
    q.t0 = 0.5;
    q.t1 = 3.5;
    q.t_offset = 4;
    return q;
  }
  Scratch s;
  const Scene scene = s.scene(kImplicit);
  const Camera camera{scene.desc.camera, scene.desc.render.width, scene.desc.render.height};
  ObjectStats stats = ObjectStats(scene.objects.size());
  const CoherentCamera coherent{scene, camera, stats};
};

/// A packet's lanes share one row cache per object: each lane's source must still restrict its
/// own ray, however the lanes' rows collide in or overflow the cache.
TEST_F(CoherentTiles, LanesKeepTheirOwnRows) {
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
        const RayQuery q = query();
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

/// The packet form of Tile::sources (what a camera packet calls) gives each lane the source
/// the lanes' calls one after the other give: the same restriction and the same hint, through
/// row caches that fill, overflow and see lanes share a row, and hints that found() updates.
TEST_F(CoherentTiles, PacketSourcesAreTheLanesOwn) {
  CoherentCamera::Tile lanes(coherent, max_packet_width), packet(coherent, max_packet_width);
  std::mt19937 random(5);
  std::uniform_int_distribution<int> column(0, 36), row(0, 22), distinct_rows(1, 3),
      count_of(1, max_packet_width);
  std::uniform_real_distribution<double> root_t(3.0, 6.0);
  int compared = 0, hinted = 0;
  // The model of the hints: per object and pixel column, the world t of the root last found
  // there (NaN: a miss, or none yet), read when a packet's sources are made.
  std::map<std::pair<size_t, int>, double> last_root;
  for (int round = 0; round < 300; ++round) {
    // Lanes on 1 to 3 rows, in runs (as a W×H packet's) or alternating.
    const int count = count_of(random);
    std::vector<double> rows(static_cast<size_t>(distinct_rows(random)));
    for (double& r : rows) r = row(random) + (round % 3 + 0.5) / 3;
    const bool runs = round % 2 == 0;
    double px[max_packet_width], py[max_packet_width];
    const PolynomialSource* const* want[max_packet_width];
    const PolynomialSource* const* got[max_packet_width];
    for (int lane = 0; lane < count; ++lane) {
      px[lane] = column(random) + 0.25;
      const size_t r = runs ? static_cast<size_t>(lane) * rows.size() / static_cast<size_t>(count)
                            : static_cast<size_t>(lane) % rows.size();
      py[lane] = rows[r];
      want[lane] = lanes.sources(px[lane], py[lane], lane);
    }
    packet.sources(px, py, count, got);
    std::vector<std::pair<std::pair<size_t, int>, double>> found;
    for (int lane = 0; lane < count; ++lane)
      for (size_t o = 0; o < scene.objects.size(); ++o) {
        ASSERT_EQ(got[lane][o] == nullptr, want[lane][o] == nullptr);
        if (!want[lane][o]) continue;
        const RayQuery q = query();
        RayPolynomial got_p, want_p;
        const bool ok = want[lane][o]->restrict(q, want_p);
        ASSERT_EQ(got[lane][o]->restrict(q, got_p), ok);
        if (!ok) continue;
        ++compared;
        EXPECT_EQ(got_p.c, want_p.c) << "lane " << lane << " object " << o;
        EXPECT_EQ(got_p.degree, want_p.degree);
        const std::pair<size_t, int> key{o, static_cast<int>(std::floor(px[lane]))};
        const auto model = last_root.find(key);
        const double hint = model == last_root.end() ? std::nan("") : model->second;
        if (std::isnan(hint)) {
          EXPECT_TRUE(std::isnan(want_p.hint));
          EXPECT_TRUE(std::isnan(got_p.hint));
        } else {
          ++hinted;
          // The query's s of that root: (t − t_offset − t0) / (t1 − t0).
          EXPECT_EQ(want_p.hint, (hint - q.t_offset - q.t0) / (q.t1 - q.t0));
          EXPECT_EQ(got_p.hint, want_p.hint);
        }
        // The same root (or miss) found on both, for the next rounds' hints.
        std::optional<Root> root;
        if (random() % 3 != 0) root = Root{root_t(random), 0};
        want[lane][o]->found(q, root);
        got[lane][o]->found(q, root);
        found.emplace_back(key, root ? q.t_offset + root->t : std::nan(""));
      }
    for (const auto& [key, t] : found) last_root[key] = t;
  }
  EXPECT_GT(compared, 500);
  EXPECT_GT(hinted, 100);
}

/// EmbreeScene::intersect_packet against intersect ray by ray, for rays from anywhere (not a
/// camera's): every field of every lane's hit, for each packet width and lane count.
void check_intersect_packet(Traversal traversal) {
  Scratch s;
  const Scene scene = s.scene(kMixed);
  std::vector<const ImplicitObject*> objects;
  for (const auto& o : scene.objects) objects.push_back(o.get());
  std::vector<MeshInstance> meshes;
  for (const auto& m : scene.meshes) meshes.push_back({m.mesh.get(), m.world_from_object});
  const EmbreeScene accel(objects, meshes, scene.desc.camera.eye, traversal);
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

TEST(Packets, IntersectPacketMatchesIntersect) {
  for (Traversal traversal : {Traversal::automatic, Traversal::embree}) {
    SCOPED_TRACE(traversal == Traversal::embree ? "embree" : "direct");
    check_intersect_packet(traversal);
  }
}

}  // namespace
}  // namespace zs
