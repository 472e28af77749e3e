// Shadow rays through their light's line pencil (render/coherent_shadow) against the same render
// with one Jet restriction per shadow ray: the same image to the bit (every shadow decided the
// same), the pencils really taken, a light inside an object's bounds left to the Jet, and the
// same image and counters on one thread as on two.
#include <cstdlib>

#include <gtest/gtest.h>

#include "render/integrator.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace zs {
namespace {

// Catalogue surfaces of degree 4, 6 and 8, placed by transforms (rotation, uniform and
// non-uniform scale) so that they shadow each other; a point light, a directional light, and a
// point light inside the Kummer surface's bounds.
constexpr const char* kScene = R"toml(
[render]
width = 160
height = 128
samples = 1
strategy = "sturm"
[camera]
eye = [2.6, 2.4, 4.6]
target = [0, 0, 0]
fov = 60
[[light]]
position = [6, 8, 7]
[[light]]
direction = [-0.3, -1, -0.4]
intensity = 0.6
[[light]]
position = [-1.6, 1.2, 0.3]
intensity = 0.3
[[object]]
name = "kummer"
surface = "kummer"
transform = [{ translate = [-1.6, 0, 0] }]
[[object]]
name = "barth"
surface = "barth_sextic"
transform = [{ rotate = { axis = [0, 1, 0], angle = 25 } }, { scale = 0.7 }, { translate = [1.8, 0.3, 0] }]
[[object]]
name = "chmutov"
surface = "chmutov_octic"
transform = [{ scale = [0.5, 0.6, 0.45] }, { translate = [0.2, -0.3, 2.0] }]
)toml";

RenderResult render_with(bool shadows, int threads) {
  const Scene scene = build_scene(parse_scene_text(kScene, "coherent_shadow.toml"));
  return render(scene, RenderOptions{.threads = threads, .coherent_shadows = shadows});
}

bool same_film(const Film& a, const Film& b, int& differing) {
  differing = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      if (a.rgba(x, y) != b.rgba(x, y) || a.normal(x, y) != b.normal(x, y) ||
          !(a.depth(x, y) == b.depth(x, y) || (std::isinf(a.depth(x, y)) && std::isinf(b.depth(x, y)))))
        ++differing;
  return differing == 0;
}

TEST(CoherentShadows, SameImageAsOneJetPerShadowRay) {
  const RenderResult pencils = render_with(true, 2);
  const RenderResult jets = render_with(false, 2);
  int differing = 0;
  EXPECT_TRUE(same_film(pencils.film, jets.film, differing)) << differing << " pixels differ";
  EXPECT_EQ(pencils.stats.shadow_rays, jets.stats.shadow_rays);
  EXPECT_GT(pencils.stats.shadow_rays, 8000u);
  // Three objects × three lights, less the light inside the Kummer surface's bounds (sphere of
  // radius 2 about (−1.6, 0, 0)): its rays there keep the Jet. (It is 2.8 bounds radii from the
  // Barth sextic and farther from the Chmutov octic, which keep theirs.)
  EXPECT_EQ(jets.stats.shadow_pencils, 0);
  EXPECT_EQ(pencils.stats.shadow_pencils, 8);
  EXPECT_GT(pencils.stats.eval.shadow_restrictions, 8000u);
  EXPECT_LT(pencils.stats.eval.shadow_restrictions, pencils.stats.shadow_rays);
  EXPECT_EQ(jets.stats.eval.shadow_restrictions, 0u);
  // Shadow rays are the only ones a pencil is offered, and only toward its own light.
  EXPECT_EQ(pencils.stats.eval.shadow_fallbacks, 0u);
  // Every restricted shadow ray is one Jet evaluation fewer; the pencils cost (n+1)² each.
  EXPECT_LT(pencils.stats.eval.evals, jets.stats.eval.evals);
  EXPECT_EQ(pencils.stats.eval.coherent - jets.stats.eval.coherent, pencils.stats.eval.shadow_restrictions);
}

TEST(CoherentShadows, SameImageAndCountersOnAnyThreadCount) {
  const RenderResult one = render_with(true, 1);
  const RenderResult two = render_with(true, 2);
  int differing = 0;
  EXPECT_TRUE(same_film(one.film, two.film, differing)) << differing << " pixels differ";
  EXPECT_EQ(to_string(one.stats.eval), to_string(two.stats.eval));
  EXPECT_EQ(one.stats.shadow_pencils, two.stats.shadow_pencils);
}

TEST(CoherentShadows, OffWithTheCoherentSwitch) {
  setenv("ZS_COHERENT_SHADOWS", "0", 1);
  const RenderResult off = render_with(true, 2);
  unsetenv("ZS_COHERENT_SHADOWS");
  EXPECT_EQ(off.stats.shadow_pencils, 0);
  EXPECT_EQ(off.stats.eval.shadow_restrictions, 0u);
}

}  // namespace
}  // namespace zs
