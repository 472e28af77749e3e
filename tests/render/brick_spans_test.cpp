// The camera's inverse (Camera::project) and the tiles' spans of occupied bricks
// (render/brick_spans) that camera rays of the uniform marchers march instead of walking the
// grid: every occupied brick a ray meets lies within its tile's spans, and a render through
// them finds the closed-form sphere. The same for a point light's spans and the shadow rays
// toward it: every brick such a ray meets lies within them, and the shadows cast through them
// are the closed-form ones. A probe frame's tiles without the spans are those of a render
// without them.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <gtest/gtest.h>

#include "render/brick_spans.h"
#include "render/camera.h"
#include "render/coherent_shadow.h"
#include "roots/coherent.h"
#include "render/integrator.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

#include "../support/random.h"

namespace zs {
namespace {

using testing_support::Random;

CameraDesc camera_desc(bool orthographic) {
  CameraDesc desc;
  desc.eye = {3.2, 2.6, 4.3};
  desc.target = {0.2, -0.1, 0.3};
  desc.fov = 40;
  desc.orthographic = orthographic;
  desc.height = 3;
  return desc;
}

TEST(Camera, ProjectFindsThePixelOfEveryPointOnItsRay) {
  // A wide image (120 × 80): a transposed aspect ratio would move every point off its pixel.
  for (const bool orthographic : {false, true}) {
    for (const double eye_offset : {0.0, 0.3}) {
      const CameraDesc desc = camera_desc(orthographic);
      const Camera camera = eye_offset == 0 ? Camera(desc, 120, 80) : Camera(desc, 120, 80, eye_offset, 5);
      Random random(11);
      for (int n = 0; n < 200; ++n) {
        const double px = random.uniform(-10, 130), py = random.uniform(-10, 90);
        const CameraRay ray = camera.ray(px, py);
        const glm::dvec3 p = ray.origin + random.uniform(0.1, 20) * ray.direction;
        double qx = 0, qy = 0;
        ASSERT_TRUE(camera.project(p, qx, qy));
        EXPECT_NEAR(qx, px, 1e-9);
        EXPECT_NEAR(qy, py, 1e-9);
      }
    }
  }
}

TEST(Camera, ProjectAgreesWithTheFieldOfView) {
  // fov 90 on a 200 × 100 image: the target is the centre; a point one unit up for each unit
  // ahead is the top edge, two units right per unit ahead the right edge (aspect 2).
  CameraDesc desc;
  desc.eye = {0, 0, 5};
  desc.target = {0, 0, 0};
  desc.fov = 90;
  const Camera camera(desc, 200, 100);
  double px = 0, py = 0;
  ASSERT_TRUE(camera.project({0, 0, 0}, px, py));
  EXPECT_NEAR(px, 100, 1e-12);
  EXPECT_NEAR(py, 50, 1e-12);
  ASSERT_TRUE(camera.project({0, 3, 2}, px, py));
  EXPECT_NEAR(px, 100, 1e-12);
  EXPECT_NEAR(py, 0, 1e-12);
  ASSERT_TRUE(camera.project({6, 0, 2}, px, py));
  EXPECT_NEAR(px, 200, 1e-12);
  EXPECT_NEAR(py, 50, 1e-12);
  EXPECT_FALSE(camera.project({0, 0, 6}, px, py));  // behind the eye
  EXPECT_FALSE(camera.project({1, 0, 5}, px, py));  // beside it
}

/// Whether the grid walk's run [a, b], without the walk's own padding, lies within one span.
bool run_within(std::span<const DistanceSpan> spans, double a, double b, double pad) {
  return std::any_of(spans.begin(), spans.end(), [&](const DistanceSpan& s) {
    return s.near <= std::min(a + pad, b) && std::max(b - pad, a) <= s.far;
  });
}

/// The spans' total length within [lo, hi].
double length_within(std::span<const DistanceSpan> spans, double lo, double hi) {
  double length = 0;
  for (const DistanceSpan& s : spans) length += std::max(0.0, std::min(s.far, hi) - std::max(s.near, lo));
  return length;
}

constexpr const char* kTorus = R"toml(
[render]
width = 120
height = 80
strategy = "march-bisect"
[camera]
eye = [3.2, 2.6, 4.3]
target = [0.2, -0.1, 0.3]
fov = 40
[[light]]
position = [6, 8, 7]
[[object]]
name = "torus"
equation = "(x^2 + y^2 + z^2 + 0.64 - 0.09)^2 - 2.56*(x^2 + y^2)"
bounds = { box = [[-1.2, -1.2, -0.4], [1.2, 1.2, 0.4]] }
transform = [{ rotate = { axis = [1, 0, 0], angle = 60 } }, { scale = [1.1, 0.9, 1] }, { translate = [0.4, -0.5, 0.2] }]
)toml";

/// What expect_spans_hold_every_brick measured: the spans' tile edge, and the length of the
/// rays' clipped segments within them.
struct SpansHeld {
  int tile = 0;
  double length = 0;
};

/// That the camera spans of the torus scene, binned within `budget` from its bricks (`node` 1)
/// or its 2 × 2 × 2 nodes (2), hold every occupied brick that 20 000 random rays meet.
SpansHeld expect_spans_hold_every_brick(double budget, int node = 1) {
  const Scene scene = build_scene(parse_scene_text(kTorus, "torus.toml"));
  const ImplicitObject& object = *scene.objects.at(0);
  const BrickGrid* grid = object.bricks();
  EXPECT_NE(grid, nullptr);
  if (!grid) return {};
  const Camera camera(scene.desc.camera, 120, 80);
  const auto spans = CameraBrickSpans::build(object, camera, 120, 80, budget, node);
  EXPECT_NE(spans, nullptr);
  if (!spans) return {};
  EXPECT_EQ(CameraBrickSpans::build(object, Camera(camera_desc(true), 120, 80), 120, 80), nullptr);
  // The rays in object space, t the world distance from the eye (unit world directions).
  const glm::dmat4 inverse = glm::inverse(object.world_from_object());
  const Bounds box = Bounds::box(object.bounds().lo, object.bounds().hi);
  Random random(5);
  double run_length = 0, span_length = 0;
  int rays_with_runs = 0;
  for (int n = 0; n < 20000; ++n) {
    const double px = random.uniform(0, 120), py = random.uniform(0, 80);
    const CameraRay ray = camera.ray(px, py);
    const glm::dvec3 o(inverse * glm::dvec4(ray.origin, 1.0));
    const glm::dvec3 d(glm::dmat3(inverse) * ray.direction);
    const std::span<const DistanceSpan> tile = spans->at(px, py);
    for (size_t s = 0; s < tile.size(); ++s) {
      EXPECT_LT(tile[s].near, tile[s].far);
      if (s > 0) {
        EXPECT_LT(tile[s - 1].far, tile[s].near);  // nearest first, disjoint
      }
    }
    auto clip = box.clip(o, d, 0, 100);
    if (!clip) continue;
    const double pad = grid->pad_for(d);
    bool any = false;
    grid->for_each_run(o, d, clip->first, clip->second, [&](double a, double b) {
      any = true;
      run_length += b - a;
      EXPECT_TRUE(run_within(tile, a, b, pad)) << "pixel (" << px << ", " << py << ") run [" << a << ", " << b << "]";
      return false;
    });
    if (!any) continue;
    ++rays_with_runs;
    span_length += length_within(tile, clip->first, clip->second);
  }
  EXPECT_GT(rays_with_runs, 1000);
  // Loose enough to hold every brick of an 8 × 8 tile, tight enough to skip most empty space.
  EXPECT_LT(span_length, 3 * node * run_length);
  return {spans->tile(), span_length};
}

TEST(CameraBrickSpans, HoldEveryOccupiedBrickARayMeets) {
  EXPECT_EQ(expect_spans_hold_every_brick(CameraBrickSpans::default_budget).tile, 1);
}

TEST(CameraBrickSpans, ASmallerBudgetBinsCoarserTilesThatStillHoldEveryBrick) {
  // What a view's coarse frames take (RenderOptions::brick_spans_share).
  const int coarse = expect_spans_hold_every_brick(CameraBrickSpans::default_budget / 256).tile;
  EXPECT_GT(coarse, 1);
  EXPECT_LE(coarse, CameraBrickSpans::max_tile);
}

TEST(CameraBrickSpans, TheGridsNodesHoldEveryBrickToo) {
  // What the lights of a view's coarse frames project (RenderOptions::light_spans_node): looser
  // than the bricks' spans (nodes were projected, not bricks), and holding every brick.
  const SpansHeld bricks = expect_spans_hold_every_brick(CameraBrickSpans::default_budget);
  const SpansHeld nodes = expect_spans_hold_every_brick(CameraBrickSpans::default_budget, 2);
  EXPECT_GT(nodes.length, 1.05 * bricks.length);
  EXPECT_GT(expect_spans_hold_every_brick(CameraBrickSpans::default_budget / 256, 2).tile, 1);
}

constexpr const char* kSphere = R"toml(
[render]
width = 96
height = 72
samples = 1
strategy = "march-bisect"
[camera]
eye = [0.5, 1.5, 5]
target = [0.3, -0.2, 0.1]
fov = 35
[[light]]
position = [6, 8, 7]
[[object]]
name = "sphere"
equation = "x^2 + y^2 + z^2 - 0.81"
bounds = { box = [[-1, -1, -1], [1, 1, 1]] }
transform = [{ translate = [0.3, -0.2, 0.1] }]
)toml";

TEST(CameraBrickSpans, MarchThroughThemFindsTheClosedFormSphere) {
  const Scene scene = build_scene(parse_scene_text(kSphere, "sphere.toml"));
  ASSERT_NE(scene.objects.at(0)->bricks(), nullptr);
  const RenderResult spans = render(scene, RenderOptions{.threads = 2, .brick_spans = true});
  const RenderResult walk = render(scene, RenderOptions{.threads = 2, .brick_spans = false});
  const Camera camera(scene.desc.camera, 96, 72);
  const glm::dvec3 centre(0.3, -0.2, 0.1);
  int hits = 0;
  for (int y = 0; y < 72; ++y)
    for (int x = 0; x < 96; ++x) {
      // |o + t·d − c|² = 0.81: t = −b − √(b² − c) with b = d·(o − c), c = |o − c|² − 0.81.
      const CameraRay ray = camera.ray(x + 0.5, y + 0.5);
      const glm::dvec3 oc = ray.origin - centre;
      const double b = glm::dot(ray.direction, oc), disc = b * b - (glm::dot(oc, oc) - 0.81);
      const float depth = spans.film.depth(x, y);
      if (disc > 1e-3) {
        ++hits;
        EXPECT_NEAR(depth, -b - std::sqrt(disc), 1e-5) << x << ", " << y;
        EXPECT_NEAR(depth, walk.film.depth(x, y), 1e-5) << x << ", " << y;
      } else if (disc < -1e-3) {
        EXPECT_TRUE(std::isinf(depth)) << x << ", " << y;
      }
    }
  EXPECT_GT(hits, 1000);
  // A ray's spans hold the bricks seen within half a pixel of its tile (≥ 1 pixel), so where a
  // brick is about a pixel across (64³ here) they are longer than its own runs: a bound against
  // spans gone loose, not a speed claim (bench/README.md has those).
  EXPECT_LT(spans.stats.eval.steps, 3 * walk.stats.eval.steps);
}

/// That a point light's spans of the torus, from its bricks (`node` 1) or its 2 × 2 × 2 nodes
/// (2), hold every occupied brick that 20 000 shadow rays toward the light meet; the length of
/// the rays' clipped segments within them.
double expect_light_spans_hold_every_brick(int node) {
  const Scene scene = build_scene(parse_scene_text(kTorus, "torus.toml"));
  const ImplicitObject& object = *scene.objects.at(0);
  const BrickGrid* grid = object.bricks();
  EXPECT_NE(grid, nullptr);
  if (!grid) return 0;
  const glm::dvec3 light(6, 8, 7);
  const auto spans = LightBrickSpans::build(object, light, LightBrickSpans::default_budget, node);
  EXPECT_NE(spans, nullptr);
  if (!spans) return 0;
  // A light inside the bounding sphere gets none (its rays walk the grid).
  EXPECT_EQ(LightBrickSpans::build(object, glm::dvec3(0.4, -0.5, 0.2)), nullptr);
  const glm::dmat4 inverse = glm::inverse(object.world_from_object());
  const Bounds box = Bounds::box(object.bounds().lo, object.bounds().hi);
  Random random(11);
  double run_length = 0, span_length = 0;
  int rays_with_runs = 0;
  for (int n = 0; n < 20000; ++n) {
    // Shadow rays as the shading makes them: from a point (here anywhere around the torus,
    // some beyond it, some between it and the light) toward the light, unit world direction.
    const glm::dvec3 p(random.uniform(-2.5, 2.5), random.uniform(-2.5, 2.5), random.uniform(-2.5, 2.5));
    const double distance = glm::length(light - p);
    const glm::dvec3 d = (light - p) / distance;
    const glm::dvec3 o(inverse * glm::dvec4(p, 1.0));
    const glm::dvec3 ld(glm::dmat3(inverse) * d);
    auto clip = box.clip(o, ld, 0, distance);
    if (!clip) continue;
    // The query as ImplicitObject::local_query makes it: origin moved to the entry.
    RayQuery q;
    q.origin = o + clip->first * ld;
    q.direction = ld;
    q.t0 = 0;
    q.t1 = clip->second - clip->first;
    q.t_offset = clip->first;
    const auto candidates = spans->candidate_spans(q);
    EXPECT_TRUE(candidates.has_value());
    if (!candidates) return 0;
    // The spans in the query's t, as ImplicitObject::search_bricks reads them.
    std::vector<DistanceSpan> in_t;
    for (const DistanceSpan& s : candidates->spans) {
      const double a = candidates->t_at_zero + candidates->t_per_unit * s.near,
                   b = candidates->t_at_zero + candidates->t_per_unit * s.far;
      in_t.push_back({std::min(a, b), std::max(a, b)});
    }
    const double pad = grid->pad_for(ld);
    bool any = false;
    grid->for_each_run(o, ld, clip->first, clip->second, [&](double a, double b) {
      any = true;
      run_length += b - a;
      EXPECT_TRUE(run_within(in_t, a, b, pad)) << "from (" << p.x << ", " << p.y << ", " << p.z << ") run [" << a
                          << ", " << b << "]";
      return false;
    });
    if (!any) continue;
    ++rays_with_runs;
    span_length += length_within(in_t, clip->first, clip->second);
  }
  EXPECT_GT(rays_with_runs, 1000);
  EXPECT_LT(span_length, 3 * node * run_length);  // a bound against spans gone loose
  return span_length;
}

TEST(LightBrickSpans, HoldEveryOccupiedBrickAShadowRayMeets) { expect_light_spans_hold_every_brick(1); }

TEST(LightBrickSpans, TheGridsNodesHoldEveryBrickAShadowRayMeets) {
  // What the lights of a view's coarse frames project (RenderOptions::light_spans_node): looser
  // than the bricks' spans, and holding every brick.
  const double bricks = expect_light_spans_hold_every_brick(1);
  EXPECT_GT(expect_light_spans_hold_every_brick(2), 1.05 * bricks);
}

constexpr const char* kShadowedSphere = R"toml(
[render]
width = 96
height = 72
samples = 1
strategy = "march-bisect"
[camera]
eye = [0, 0.5, 6]
target = [0, 0, 0]
fov = 40
[[light]]
position = [4, 6, 5]
[material.matte]
diffuse = [0.8, 0.8, 0.8]
specular = [0, 0, 0]
ambient = [0, 0, 0]
[[object]]
name = "floor ball"
equation = "x^2 + (y + 41)^2 + z^2 - 1600"
bounds = { box = [[-4, -1.5, -4], [4, -0.9, 4]] }
material = "matte"
[[object]]
name = "caster"
equation = "(x - 0.2)^2 + (y - 0.4)^2 + z^2 - 0.36"
bounds = { box = [[-0.5, -0.3, -0.7], [0.9, 1.1, 0.7]] }
material = "matte"
)toml";

TEST(LightBrickSpans, ShadowsThroughThemAreTheClosedFormOnes) {
  const Scene scene = build_scene(parse_scene_text(kShadowedSphere, "shadow.toml"));
  ASSERT_NE(scene.objects.at(0)->bricks(), nullptr);
  ASSERT_NE(scene.objects.at(1)->bricks(), nullptr);
  // From the bricks, and from the 2 × 2 × 2 nodes as a view's coarse frames take them: the
  // same shadows, the looser spans marched in more steps.
  uint64_t steps[3] = {};
  for (const int node : {1, 2}) {
    const RenderResult spans =
        render(scene, RenderOptions{.threads = 2, .brick_spans = true, .light_spans_node = node});
    const Camera camera(scene.desc.camera, 96, 72);
    const glm::dvec3 light(4, 6, 5), ball(0, -41, 0), caster(0.2, 0.4, 0);
    // The first root of |o + t·d − c|² = r² (unit d), or −1.
    auto sphere_hit = [](const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& c, double r) {
      const glm::dvec3 oc = o - c;
      const double b = glm::dot(d, oc), disc = b * b - (glm::dot(oc, oc) - r * r);
      return disc < 0 ? -1.0 : -b - std::sqrt(disc);
    };
    int shadowed = 0, lit = 0;
    for (int y = 0; y < 72; ++y)
      for (int x = 0; x < 96; ++x) {
        const CameraRay ray = camera.ray(x + 0.5, y + 0.5);
        if (sphere_hit(ray.origin, ray.direction, caster, 0.6) > 0) continue;
        const double t = sphere_hit(ray.origin, ray.direction, ball, 40);
        if (t < 0) continue;
        const glm::dvec3 p = ray.origin + t * ray.direction;
        if (std::abs(p.x) > 3.9 || std::abs(p.z) > 3.9) continue;  // the floor's box edge
        const glm::dvec3 n = glm::normalize(p - ball), l = glm::normalize(light - p);
        if (glm::dot(n, l) < 0.05) continue;
        // In shadow when the segment to the light crosses the caster; skip the penumbra's
        // closed-form ambiguity near its rim (the segment's distance to the centre ≈ r).
        const glm::dvec3 pc = caster - p;
        const double along = glm::dot(pc, l);
        const double miss = glm::length(pc - along * l);
        if (std::abs(miss - 0.6) < 0.02) continue;
        const bool in_shadow = along > 0 && miss < 0.6;
        const float r = spans.film.rgba(x, y)[0];
        if (in_shadow) {
          ++shadowed;
          EXPECT_EQ(r, 0.0f) << x << ", " << y;  // no ambient, no specular: black
        } else {
          ++lit;
          EXPECT_NEAR(r, 0.8 * glm::dot(n, l) / 1.0, 0.02) << x << ", " << y;
        }
      }
    EXPECT_GT(shadowed, 50) << node;
    EXPECT_GT(lit, 1000) << node;
    steps[node] = spans.stats.eval.steps;
  }
  EXPECT_GT(steps[2], steps[1]);
  // Both objects' shadow rays read the light's spans.
  ObjectStats stats(scene.objects.size());
  EXPECT_EQ(CoherentShadows(scene, stats, true, true).light_spans(), 2);
  EXPECT_EQ(CoherentShadows(scene, stats, true, false).light_spans(), 0);
}

/// That a probe render of `scene` (RenderOptions::brick_spans_probe) under `options` renders
/// one tile in `every` as a render without the spans does (the camera's and the lights'), the
/// rest as one with them: per pixel the same colour, marching steps and evaluations as the one
/// or the other, and each kind's tiles timed.
void expect_probe_tiles_are_each_ways(const Scene& scene, RenderOptions options) {
  constexpr int every = 4;
  options.threads = 2;
  options.planes = FilmPlanes::all();
  options.brick_spans = true;
  RenderOptions without = options, probe = options;
  without.brick_spans = false;
  probe.brick_spans_probe = every;
  const RenderResult a = render(scene, options), b = render(scene, without), p = render(scene, probe);
  const int tile = scene.desc.render.tile_size, width = p.film.width(), height = p.film.height();
  const int columns = (width + tile - 1) / tile, rows = (height + tile - 1) / tile;
  int probe_tiles = 0, differ[2] = {0, 0};
  for (int row = 0; row < rows; ++row)
    for (int column = 0; column < columns; ++column) {
      const bool without_spans = spans_probe_tile(column, row, every);
      probe_tiles += without_spans;
      const Film& expected = without_spans ? b.film : a.film;
      for (int y = row * tile; y < std::min(height, (row + 1) * tile); ++y)
        for (int x = column * tile; x < std::min(width, (column + 1) * tile); ++x) {
          EXPECT_EQ(p.film.steps(x, y), expected.steps(x, y)) << x << ", " << y;
          EXPECT_EQ(p.film.evals(x, y), expected.evals(x, y)) << x << ", " << y;
          EXPECT_EQ(p.film.rgba(x, y), expected.rgba(x, y)) << x << ", " << y;
          differ[without_spans] += a.film.steps(x, y) != b.film.steps(x, y);
        }
    }
  // The two ways march differently on both kinds of tile, so the comparison tells them apart.
  EXPECT_GT(differ[0], 100);
  EXPECT_GT(differ[1], 100);
  EXPECT_GT(probe_tiles, 0);
  EXPECT_EQ(p.stats.probe.tiles[0], probe_tiles);
  EXPECT_EQ(p.stats.probe.tiles[1], columns * rows - probe_tiles);
  EXPECT_GT(p.stats.probe.seconds[0], 0);
  EXPECT_GT(p.stats.probe.seconds[1], 0);
  EXPECT_GT(p.stats.spans_setup_seconds, 0);
  EXPECT_LE(p.stats.spans_setup_seconds, p.stats.setup_seconds);
  EXPECT_EQ(a.stats.probe.tiles[0] + a.stats.probe.tiles[1], 0);  // no probe asked for
  EXPECT_EQ(b.stats.spans_setup_seconds, 0);
}

TEST(BrickSpansProbe, ItsTilesAreARenderWithoutTheSpansAndTheOthersOneWithThem) {
  const Scene scene = build_scene(parse_scene_text(kShadowedSphere, "shadow.toml"));
  expect_probe_tiles_are_each_ways(scene, {});
  // Camera rays one by one, each hit shaded alone (the scalar shade).
  expect_probe_tiles_are_each_ways(scene, {.packets = {0, 0}, .packet_shadows = PacketShading::off});
}

TEST(BrickSpansProbe, ItsTilesKeepTheLightsPencils) {
  // The caster under sturm: no bricks, its shadow rays restricted by the light's pencil in
  // either way (a Jet restriction instead would count an evaluation a shadow ray).
  std::string text = kShadowedSphere;
  const std::string caster = "name = \"caster\"\n";
  text.replace(text.find(caster), caster.size(), caster + "strategy = \"sturm\"\n");
  const Scene scene = build_scene(parse_scene_text(text, "shadow.toml"));
  ASSERT_EQ(scene.objects.at(1)->bricks(), nullptr);
  expect_probe_tiles_are_each_ways(scene, {});
  ObjectStats stats(scene.objects.size());
  const CoherentShadows shadows(scene, stats, true, true);
  ASSERT_EQ(shadows.count(), 1);       // the caster's pencil
  ASSERT_EQ(shadows.light_spans(), 1);  // the floor's spans
  const PolynomialSource* const* pencils = shadows.sources(0, false);
  ASSERT_NE(pencils, nullptr);
  EXPECT_EQ(pencils[0], nullptr);
  EXPECT_NE(pencils[1], nullptr);
  EXPECT_EQ(pencils[1], shadows.sources(0, true)[1]);
}

TEST(BrickSpansProbe, ItsTilesSpreadOverTheImage) {
  // One in `every` of any row's or column's tiles, give or take one.
  for (const int every : {4, 8}) {
    for (int row = 0; row < 40; ++row) {
      int in_row = 0;
      for (int column = 0; column < 40; ++column) in_row += spans_probe_tile(column, row, every);
      EXPECT_NEAR(in_row, 40.0 / every, 1) << every << " row " << row;
    }
    for (int column = 0; column < 40; ++column) {
      int in_column = 0;
      for (int row = 0; row < 40; ++row) in_column += spans_probe_tile(column, row, every);
      EXPECT_NEAR(in_column, 40.0 / every, 1) << every << " column " << column;
    }
  }
}

}  // namespace
}  // namespace zs
