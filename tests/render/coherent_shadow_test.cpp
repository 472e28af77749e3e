// Shadow rays through their light's line pencil (render/coherent_shadow) against the same render
// with one Jet restriction per shadow ray: the same image to the bit (every shadow decided the
// same), the pencils really taken, a light inside an object's bounds left to the Jet, a light
// close to the bounds served by tiled pencils, and the same image and counters on one thread as
// on two.
#include <cstdlib>

#include <gtest/gtest.h>

#include "render/coherent_shadow.h"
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

// Labs' septic (bounds radius 9.55, scaled to 1.91) under bench/vs_povray.sh's light direction
// at 1.28 bounds radii — spread 1.6, 1.6⁷ > 4: 3×3 tiles — and the Chmutov octic (radius 1.88)
// beside it, 1.48 of its radii from the same light (spread 1.36, 1.36⁸ > 4: 2×2 tiles); a far
// directional light that both take with one fit.
constexpr const char* kTiledScene = R"toml(
[render]
width = 160
height = 128
samples = 1
strategy = "sturm"
[camera]
eye = [1.0, 2.5, 7.5]
target = [1.2, 0, 0]
fov = 55
[[light]]
position = [1.2, 1.6, 1.4]
[[light]]
direction = [-0.2, -1, -0.5]
intensity = 0.5
[[object]]
name = "labs"
surface = "labs_septic"
transform = [{ scale = 0.2 }]
[[object]]
name = "chmutov"
surface = "chmutov_octic"
transform = [{ translate = [3, 0, 0] }]
)toml";

RenderResult render_with(bool shadows, int threads, const char* text = kScene) {
  const Scene scene = build_scene(parse_scene_text(text, "coherent_shadow.toml"));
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

TEST(CoherentShadows, TiledPencilsForALightCloseToTheBounds) {
  const Scene scene = build_scene(parse_scene_text(kTiledScene, "tiled.toml"));
  ObjectStats stats(scene.objects.size());
  const CoherentShadows shadows(scene, stats);
  // Both objects × both lights; the point light's pencils tiled 3×3 and 2×2, the directional
  // light's one fit each: (n+1)² Jet evaluations per fit.
  EXPECT_EQ(shadows.count(), 4);
  EXPECT_EQ(shadows.fits(), 9 + 4 + 1 + 1);
  EXPECT_EQ(stats[0].evals, static_cast<uint64_t>((9 + 1) * 8 * 8));
  EXPECT_EQ(stats[1].evals, static_cast<uint64_t>((4 + 1) * 9 * 9));

  const RenderResult pencils = render_with(true, 2, kTiledScene);
  const RenderResult jets = render_with(false, 2, kTiledScene);
  int differing = 0;
  EXPECT_TRUE(same_film(pencils.film, jets.film, differing)) << differing << " pixels differ";
  EXPECT_EQ(pencils.stats.shadow_pencils, 4);
  EXPECT_EQ(pencils.stats.shadow_rays, jets.stats.shadow_rays);
  EXPECT_GT(pencils.stats.shadow_rays, 5000u);
  // Every shadow ray that reaches an object's bounds is restricted by its pencil.
  EXPECT_GT(pencils.stats.eval.shadow_restrictions, 4000u);
  EXPECT_EQ(pencils.stats.eval.shadow_fallbacks, 0u);
  EXPECT_EQ(pencils.stats.eval.coherent - jets.stats.eval.coherent, pencils.stats.eval.shadow_restrictions);
  EXPECT_LT(pencils.stats.eval.evals, jets.stats.eval.evals);
  const RenderResult one = render_with(true, 1, kTiledScene);
  EXPECT_TRUE(same_film(one.film, pencils.film, differing)) << differing << " pixels differ";
  EXPECT_EQ(to_string(one.stats.eval), to_string(pencils.stats.eval));
}

TEST(CoherentShadows, SameImageAndCountersOnAnyThreadCount) {
  const RenderResult one = render_with(true, 1);
  const RenderResult two = render_with(true, 2);
  int differing = 0;
  EXPECT_TRUE(same_film(one.film, two.film, differing)) << differing << " pixels differ";
  EXPECT_EQ(to_string(one.stats.eval), to_string(two.stats.eval));
  EXPECT_EQ(one.stats.shadow_pencils, two.stats.shadow_pencils);
}

/// coherent = false turns the shadow pencils off with the camera's restriction, whatever
/// coherent_shadows says (--tune coherent=off; coherent_shadows=off is render_with(false)).
TEST(CoherentShadows, OffWithTheCoherentSwitch) {
  const Scene scene = build_scene(parse_scene_text(kScene, "coherent_shadow.toml"));
  const RenderResult on = render(scene, RenderOptions{.threads = 2});
  const RenderResult off =
      render(scene, RenderOptions{.threads = 2, .coherent = false, .coherent_shadows = true});
  EXPECT_GT(on.stats.shadow_pencils, 0);
  EXPECT_EQ(off.stats.shadow_pencils, 0);
  EXPECT_EQ(off.stats.eval.shadow_restrictions, 0u);
  EXPECT_EQ(off.stats.eval.coherent, 0u);
}

}  // namespace
}  // namespace zs
