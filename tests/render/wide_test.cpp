// A packet's camera and shadow rays searched together (roots/march_wide, through
// ImplicitObject::first_hits and occluded_many; sturm's hinted camera rays, roots/polynomial_wide) against the same render with each ray searched
// alone (RenderOptions::wide = false): every film plane the same bits and the same work, with
// bricks and their spans, without bricks, beside a mesh, for any packet shape and thread count.
#include <gtest/gtest.h>

#include "packet_fixtures.h"

namespace zs {
namespace {

using namespace packet_testing;

// Barth's sextic by march-bisect, two point lights (shadow rays toward both), bricks as the
// strategy asks (64³, camera and light spans), 4 samples: the examples/default.toml set-up.
constexpr const char* kBarth = R"toml(
[render]
width = 41
height = 29
samples = 4
tile_size = 6
strategy = "march-bisect"
[camera]
eye = [2.8, 2.0, 4.6]
fov = 40
[[light]]
position = [6, 8, 7]
[[light]]
position = [-7, 2, 3]
[[object]]
equation = "(1 + 2*phi)*(x^2 + y^2 + z^2 - 1)^2 - 4*(phi^2*x^2 - y^2)*(phi^2*y^2 - z^2)*(phi^2*z^2 - x^2)"
bounds = { sphere = 1.8 }
)toml";

// One march-bisect object (a gyroid slab: not a polynomial) beside a mesh
// quad in front of it and a floor under it: Embree traces the meshes, the wide path the rest of
// each ray, and shadows fall both ways.
constexpr const char* kBesideMesh = R"toml(
[render]
width = 30
height = 26
samples = 2
tile_size = 7
[camera]
eye = [0.5, 1.5, 5]
target = [0, 0.3, 0]
fov = 45
[[light]]
position = [3, 6, 4]
[[object]]
name = "gyroid"
equation = "sin(3*x)*cos(3*y) + sin(3*y)*cos(3*z) + sin(3*z)*cos(3*x)"
bounds = { box = [[-1, -1, -0.4], [1, 1, 0.4]] }
strategy = { name = "march-bisect", step = 0.01 }
[[object]]
mesh = "quad.off"
transform = [{ rotate = { axis = [0, 1, 0], angle = 25 } }, { translate = [-0.7, 0.2, 1.4] }]
[[object]]
mesh = "floor.off"
transform = [{ translate = [0, -1.05, 0] }]
)toml";

// NaN where x < −0.2 (sqrt): rays that sample there are handed back to the one-ray path. The
// eye is on the NaN side, so camera rays enter f's domain and find their roots past its edge.
constexpr const char* kDomain = R"toml(
[render]
width = 40
height = 30
samples = 4
strategy = "march-bisect"
[camera]
eye = [-3.5, 1, 1.5]
target = [0.2, 0, 0]
fov = 45
[[light]]
position = [-4, 5, 3]
[[object]]
equation = "sqrt(x + 0.2) - 0.6 + 0.3*y*y + 0.2*z*z"
bounds = { sphere = 1.5 }
)toml";

RenderResult render_wide(const Scene& scene, bool wide, PacketShape shape, int threads) {
  RenderOptions options;
  options.threads = threads;
  options.packets = shape;
  options.wide = wide;
  return render(scene, options);
}

void expect_wide_matches_one_by_one(const Scene& scene, const char* what) {
  SCOPED_TRACE(what);
  const RenderResult alone = render_wide(scene, false, {8, 1}, 1);
  // Not a trivial picture: hits and misses, shadow rays, brackets refined.
  EXPECT_GT(alone.stats.hits, 200u);
  EXPECT_LT(alone.stats.hits, alone.stats.primary_rays);
  EXPECT_GT(alone.stats.shadow_rays, 100u);
  EXPECT_GT(alone.stats.eval.refine_iterations, 1000u);
  for (const PacketShape& shape : {PacketShape{8, 1}, PacketShape{4, 2}, PacketShape{2, 1}})
    for (int threads : {1, 2}) {
      const RenderResult wide = render_wide(scene, true, shape, threads);
      expect_same_render(alone, wide,
                         std::to_string(shape.width) + "x" + std::to_string(shape.height) + ", " +
                             std::to_string(threads) + " threads");
      EXPECT_EQ(wide.stats.eval.refine_iterations, alone.stats.eval.refine_iterations);
      EXPECT_EQ(wide.stats.eval.brackets, alone.stats.eval.brackets);
      EXPECT_EQ(wide.stats.eval.nonfinite, alone.stats.eval.nonfinite);
    }
}

TEST(WidePackets, BrickSpansScenesMatchOneRayAtATime) {
  Scratch s;
  const Scene scene = s.scene(kBarth);
  ASSERT_NE(scene.objects[0]->bricks(), nullptr);
  ASSERT_TRUE(scene.objects[0]->wide());
  expect_wide_matches_one_by_one(scene, "bricks and spans");
}

TEST(WidePackets, ScenesWithoutBricksMatchOneRayAtATime) {
  Scratch s;
  Scene scene = s.scene(kBarth);
  scene.objects[0]->set_bricks(0);
  ASSERT_TRUE(scene.objects[0]->wide());
  expect_wide_matches_one_by_one(scene, "no bricks");
}

TEST(WidePackets, BesideMeshesMatchesOneRayAtATime) {
  Scratch s;
  const Scene scene = s.scene(kBesideMesh);
  ASSERT_EQ(scene.meshes.size(), 2u);
  expect_wide_matches_one_by_one(scene, "beside meshes");
}

TEST(WidePackets, RaysHandedBackAtNaNSamplesMatchOneRayAtATime) {
  Scratch s;
  const Scene scene = s.scene(kDomain);
  const RenderResult alone = render_wide(scene, false, {8, 1}, 1);
  EXPECT_GT(alone.stats.eval.nonfinite, 1000u);  // the NaN samples are there
  expect_wide_matches_one_by_one(scene, "NaN domain");
}

TEST(WidePackets, TheUniformMarchesGoWide) {
  // The march-* strategies go wide (roots/march_wide); the others keep the one-ray path.
  Scratch s;
  for (const char* strategy : {"sturm", "sphere-trace", "interval"}) {
    std::string text = kBarth;
    text.replace(text.find("march-bisect"), 12, strategy);
    EXPECT_FALSE(s.scene(text.c_str()).objects[0]->wide()) << strategy;
  }
  std::string single = kBarth;
  single.replace(single.find("strategy = \"march-bisect\""), 25,
                 "strategy = \"march-bisect\"\nprecision = \"float\"");
  const Scene in_float = s.scene(single.c_str());
  ASSERT_EQ(in_float.objects[0]->precision, Precision::single);
  EXPECT_TRUE(in_float.objects[0]->wide()) << "float";
}

TEST(WidePackets, TheOtherRefinersMatchOneRayAtATime) {
  Scratch s;
  for (const char* strategy : {"march-illinois", "march-toms748", "march-newton"}) {
    std::string text = kBarth;
    text.replace(text.find("march-bisect"), 12, strategy);
    const Scene scene = s.scene(text.c_str());
    ASSERT_TRUE(scene.objects[0]->wide()) << strategy;
    expect_wide_matches_one_by_one(scene, strategy);
  }
}

TEST(WidePackets, SturmPacketsMatchOneRayAtATime) {
  // sturm's camera rays: a packet's coherent polynomials settled together where their hints
  // prove the root (roots/polynomial_wide), the rest one by one; the same film, and the same
  // work, as each ray of the same packets searched alone, since a lane's hint never comes from
  // another lane of its packet. (The hints follow the packet shape, so shapes are compared
  // with themselves.)
  Scratch s;
  std::string text = kBarth;
  text.replace(text.find("march-bisect"), 12, "sturm");
  const Scene scene = s.scene(text.c_str());
  ASSERT_FALSE(scene.objects[0]->wide());  // not the march's wide path
  for (const PacketShape& shape : {PacketShape{8, 1}, PacketShape{4, 2}, PacketShape{2, 1}}) {
    const std::string name = std::to_string(shape.width) + "x" + std::to_string(shape.height);
    const RenderResult alone = render_wide(scene, false, shape, 1);
    EXPECT_GT(alone.stats.eval.coherent, 1000u) << name;  // the coherent camera serves the rays
    EXPECT_GT(alone.stats.eval.refine_iterations, 1000u) << name;
    for (int threads : {1, 2}) {
      const RenderResult wide = render_wide(scene, true, shape, threads);
      expect_same_render(alone, wide, name + ", " + std::to_string(threads) + " threads");
      EXPECT_EQ(wide.stats.eval.refine_iterations, alone.stats.eval.refine_iterations) << name;
      EXPECT_EQ(wide.stats.eval.brackets, alone.stats.eval.brackets) << name;
    }
  }
}

TEST(WidePackets, FloatScenesMatchOneRayAtATime) {
  Scratch s;
  std::string text = kBarth;
  text.replace(text.find("strategy = \"march-bisect\""), 25,
               "strategy = \"march-bisect\"\nprecision = \"float\"");
  Scene scene = s.scene(text.c_str());
  scene.objects[0]->set_bricks(0);  // float objects get no bricks by default; none needed here
  expect_wide_matches_one_by_one(scene, "float");
}

}  // namespace
}  // namespace zs
