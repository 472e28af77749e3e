// accel/object_list: a scene without meshes traced without Embree — hits against the closed-form
// ray–sphere intersection, the nearest of overlapping objects, occlusion, and the same objects,
// roots and occlusion as the Embree path over a fan of rays.
#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "accel/embree_scene.h"
#include "accel/object_list.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace zs {
namespace {

Scene scene_from(const std::string& text) { return build_scene(parse_scene_text(text, "test.toml")); }

std::vector<const ImplicitObject*> objects_of(const Scene& scene) {
  std::vector<const ImplicitObject*> objects;
  for (const auto& o : scene.objects) objects.push_back(o.get());
  return objects;
}

/// Two unit spheres at x = ±1.5 and a torus around the origin, placed by translation; every
/// strategy exact to 1e-12.
const char* kThree = R"toml(
[[object]]
equation = "x^2 + y^2 + z^2 - 1"
bounds = { sphere = 1.1 }
strategy = { name = "sturm" }
transform = [{ translate = [1.5, 0, 0] }]
[[object]]
equation = "x^2 + y^2 + z^2 - 1"
bounds = { sphere = 1.1 }
strategy = { name = "march-bisect", step = 0.01, tolerance = 1e-12 }
transform = [{ translate = [-1.5, 0, 0] }]
[[object]]
equation = "(x^2 + y^2 + z^2 + 0.8^2 - 0.3^2)^2 - 4*0.8^2*(x^2 + y^2)"
bounds = { box = [[-1.2, -1.2, -0.4], [1.2, 1.2, 0.4]] }
strategy = { name = "sturm" }
)toml";

/// Where o + t·d (|d| = 1) first meets the sphere |p − c| = r, or NaN.
double sphere_t(glm::dvec3 o, glm::dvec3 d, glm::dvec3 c, double r) {
  const glm::dvec3 oc = o - c;
  const double b = glm::dot(oc, d), disc = b * b - (glm::dot(oc, oc) - r * r);
  return disc < 0 ? NAN : -b - std::sqrt(disc);
}

/// The Root contract: the true root lies in [t, t + t_err], and the bracket is tight (the
/// strategies' tolerance: 1e-9 of the bounds diagonal, about 4e-9 here).
void expect_brackets(const std::optional<SceneHit>& hit, double t_true) {
  ASSERT_TRUE(hit);
  EXPECT_LE(hit->root.t, t_true + 1e-12);
  EXPECT_GE(hit->root.t + hit->root.t_err, t_true - 1e-12);
  EXPECT_LT(hit->root.t_err, 1e-8);
}

TEST(ObjectList, ASceneWithoutMeshesBuildsNoEmbreeScene) {
  const Scene scene = scene_from(kThree);
  EXPECT_FALSE(EmbreeScene(objects_of(scene)).uses_embree());
  EXPECT_TRUE(EmbreeScene(objects_of(scene), {}, {}, Traversal::embree).uses_embree());
  EXPECT_TRUE(EmbreeScene(objects_of(scene), {}, {}, Traversal::embree).implicits_in_embree());
}

TEST(ObjectList, ManyObjectsGoToEmbree) {
  std::string text;
  for (size_t i = 0; i <= ObjectList::max_objects; ++i)
    text += "[[object]]\nequation = \"x^2 + y^2 + z^2 - 0.1\"\nbounds = { sphere = 0.5 }\n"
            "transform = [{ translate = [" + std::to_string(i) + ", 0, 0] }]\n";
  const Scene scene = scene_from(text);
  EXPECT_TRUE(EmbreeScene(objects_of(scene)).uses_embree());
}

TEST(ObjectList, NearestOfThreeObjectsMatchesTheClosedForm) {
  const Scene scene = scene_from(kThree);
  const EmbreeScene accel(objects_of(scene));
  ASSERT_FALSE(accel.uses_embree());
  ObjectStats stats(3);
  // Along the x axis from x = 5: the right sphere's near side at x = 2.5 (t = 2.5); the torus
  // (at x = 1.1 … 0.5) and the left sphere lie behind it.
  auto hit = accel.intersect({5, 0, 0}, {-1, 0, 0}, 0, INFINITY, stats);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->object, 0);
  expect_brackets(hit, 2.5);
  // Along x through the torus's tube from x = 1.4, inside the right sphere: the tube's outer
  // side at x = 1.1 (t = 0.3) comes before the sphere's far wall at x = 0.5.
  hit = accel.intersect({1.4, 0, 0}, {-1, 0, 0}, 0, INFINITY, stats);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->object, 2);
  expect_brackets(hit, 0.3);
  // Above the tube (z = 0.5): the right sphere's far wall, then (past t_min) the left sphere.
  hit = accel.intersect({1.4, 0, 0.5}, {-1, 0, 0}, 0, INFINITY, stats);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->object, 0);
  expect_brackets(hit, std::sqrt(0.75) - 0.1);
  hit = accel.intersect({1.4, 0, 0.5}, {-1, 0, 0}, 1.0, INFINITY, stats);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->object, 1);
  expect_brackets(hit, 2.9 - std::sqrt(0.75));
  // Oblique rays toward the left sphere, above the torus: the closed form.
  for (double y : {0.3, 0.6, 0.9}) {
    const glm::dvec3 o(-1.5, y, 5), d(0, 0, -1);
    hit = accel.intersect(o, d, 0, INFINITY, stats);
    ASSERT_TRUE(hit) << y;
    EXPECT_EQ(hit->object, 1) << y;
    expect_brackets(hit, sphere_t(o, d, {-1.5, 0, 0}, 1));
  }
  // t_max before the first surface: nothing.
  EXPECT_FALSE(accel.intersect({5, 0, 0}, {-1, 0, 0}, 0, 2.4, stats));
  EXPECT_FALSE(accel.intersect({0, 5, 5}, {0, 0, -1}, 0, INFINITY, stats));
}

TEST(ObjectList, OcclusionMatchesTheClosedForm) {
  const Scene scene = scene_from(kThree);
  const EmbreeScene accel(objects_of(scene));
  ObjectStats stats(3);
  EXPECT_TRUE(accel.occluded({5, 0, 0}, {-1, 0, 0}, 0, INFINITY, stats));
  EXPECT_TRUE(accel.occluded({5, 0, 0}, {-1, 0, 0}, 0, 2.6, stats));
  EXPECT_FALSE(accel.occluded({5, 0, 0}, {-1, 0, 0}, 0, 2.4, stats));
  // Down through the torus's hole (0.2 from the axis, the tube spans 0.5 … 1.1): nothing.
  EXPECT_FALSE(accel.occluded({0, 0.2, 5}, {0, 0, -1}, 0, INFINITY, stats));
  // Down through the tube's centre line (0.8 from the axis): its top at z = 0.3, t = 4.7.
  EXPECT_TRUE(accel.occluded({0, 0.8, 5}, {0, 0, -1}, 0, INFINITY, stats));
  EXPECT_TRUE(accel.occluded({0, 0.8, 5}, {0, 0, -1}, 0, 4.8, stats));
  EXPECT_FALSE(accel.occluded({0, 0.8, 5}, {0, 0, -1}, 0, 4.6, stats));
}

/// A unit square of two triangles in the plane z = z0 (x, y in [−s, s]), facing +z.
TriangleMesh square(float z0, float size) {
  TriangleMesh m;
  m.positions = {{-size, -size, z0}, {size, -size, z0}, {size, size, z0}, {-size, size, z0}};
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

/// Meshes beside implicit objects: Embree holds the square alone, the spheres and torus stay
/// outside it, and the nearer hit wins either way round; occlusion by either.
TEST(ObjectList, MeshesAndImplicitObjectsTheNearerWins) {
  const Scene scene = scene_from(kThree);
  const TriangleMesh front = square(2.0f, 3.0f), back = square(-2.0f, 3.0f);
  const std::vector<MeshInstance> meshes = {{&front, glm::dmat4(1.0)}, {&back, glm::dmat4(1.0)}};
  const EmbreeScene accel(objects_of(scene), meshes);
  ASSERT_TRUE(accel.uses_embree());
  ASSERT_FALSE(accel.implicits_in_embree());
  ObjectStats stats(3);
  // Down −z through the right sphere's centre from z = 5: the front square at z = 2 (t = 3)
  // before the sphere at z = 1.
  auto hit = accel.intersect({1.5, 0, 5}, {0, 0, -1}, 0, INFINITY, stats);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->kind, SceneHit::Kind::mesh);
  EXPECT_EQ(hit->object, 0);
  EXPECT_NEAR(hit->root.t, 3.0, 1e-6);
  // From z = 1.5, under the front square: the sphere's top at z = 1 (t = 0.5).
  hit = accel.intersect({1.5, 0, 1.5}, {0, 0, -1}, 0, INFINITY, stats);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->kind, SceneHit::Kind::implicit);
  EXPECT_EQ(hit->object, 0);
  expect_brackets(hit, 0.5);
  // Between the objects (x = 0, y = 0.2: the torus's hole): the back square at z = −2.
  hit = accel.intersect({0, 0.2, 1.5}, {0, 0, -1}, 0, INFINITY, stats);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->kind, SceneHit::Kind::mesh);
  EXPECT_EQ(hit->object, 1);
  EXPECT_NEAR(hit->root.t, 3.5, 1e-6);
  // Occlusion: by the sphere alone (from under the front square), by the square alone (up
  // from inside the hole), by nothing (t_max short of both).
  EXPECT_TRUE(accel.occluded({1.5, 0, 1.5}, {0, 0, -1}, 0, 1, stats));
  EXPECT_TRUE(accel.occluded({0, 0.2, 0}, {0, 0, 1}, 0, INFINITY, stats));
  EXPECT_FALSE(accel.occluded({0, 0.2, 0}, {0, 0, 1}, 0, 1.9, stats));
  EXPECT_FALSE(accel.occluded({1.5, 0, 1.5}, {0, 0, -1}, 0, 0.4, stats));
}

TEST(ObjectList, SameRootsAndObjectsAsEmbree) {
  const Scene scene = scene_from(kThree);
  const auto objects = objects_of(scene);
  const glm::dvec3 eye(0.7, 2.1, 5.3);
  const EmbreeScene direct(objects, {}, eye), embree(objects, {}, eye, Traversal::embree);
  ASSERT_TRUE(embree.uses_embree());
  ObjectStats a(3), b(3);
  int hits = 0;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i) {
      // Through the points (−2.4 … 2.3, −1 … 1.3, 0): all three objects and the gaps.
      const glm::dvec3 d = glm::normalize(glm::dvec3(-3.1 + 0.12 * i, -3.1 + 0.06 * j, -5.3));
      const auto h1 = direct.intersect(eye, d, 0, INFINITY, a);
      const auto h2 = embree.intersect(eye, d, 0, INFINITY, b);
      ASSERT_EQ(h1.has_value(), h2.has_value()) << i << "," << j;
      if (!h1) continue;
      ++hits;
      EXPECT_EQ(h1->object, h2->object) << i << "," << j;
      // The object's search may run on another t range (Embree calls the objects in its own
      // order, each with the range left so far), so the root agrees to the strategies'
      // tolerance, not always to the bit.
      EXPECT_NEAR(h1->root.t, h2->root.t, 1e-9) << i << "," << j;
      // A shadow ray from just off the hit toward a light, both ways.
      const glm::dvec3 p = eye + h1->root.t * d, light(4, 6, 3);
      const glm::dvec3 l = light - p;
      const glm::dvec3 o = p + 1e-6 * glm::normalize(eye - p);
      EXPECT_EQ(direct.occluded(o, l, 1e-9, 1, a), embree.occluded(o, l, 1e-9, 1, b))
          << i << "," << j;
    }
  EXPECT_GT(hits, 300);  // the fan sees all three objects, not just background
}

}  // namespace
}  // namespace zs
