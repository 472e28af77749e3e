// Irrlicht's skybox from Debian's libirrlicht-doc, turned into OpenGL-convention cube faces by
// scripts/fetch-data: across every one of the cube's 12 edges the sky is continuous — the colour
// just either side of an edge differs far less than colours a few degrees apart.
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "render/environment.h"
#include "../support/require.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

TEST(RealData, SkyboxFacesMeetWithoutSeams) {
  const char* env = std::getenv("ZS_DATA_DIR");
  const fs::path sky = (env && *env ? fs::path(env) : fs::path(ZS_SOURCE_DIR) / "build" / "data") / "sky";
  if (!fs::exists(sky / "sky_nz.png")) ZS_SKIP_OR_FAIL(sky.string() + " is absent: run scripts/fetch-data");
  EnvironmentDesc desc;
  desc.kind = EnvironmentDesc::Kind::cubemap;
  desc.path.value = (sky / "sky_{face}.png").string();
  TextureCache textures;
  const Environment environment(desc, &textures);

  const glm::dvec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  double across = 0, apart = 0;
  int samples = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b)
      for (int sa : {-1, 1})
        for (int sb : {-1, 1}) {
          // The edge between faces ±a and ±b runs along the third axis.
          const glm::dvec3 edge = double(sa) * axes[a] + double(sb) * axes[b];
          const glm::dvec3 along = axes[3 - a - b];
          for (double s = -0.8; s <= 0.8; s += 0.1) {
            const glm::dvec3 d = edge + s * along;
            const glm::dvec3 ea = 0.004 * sa * axes[a], eb = 0.004 * sb * axes[b];
            const glm::dvec3 on_a = environment.radiance(d + ea - eb);  // just on face ±a
            const glm::dvec3 on_b = environment.radiance(d - ea + eb);  // just on face ±b
            const glm::dvec3 far = environment.radiance(d + 0.15 * (double(sa) * axes[a]) - 0.15 * (double(sb) * axes[b]));
            across += glm::length(on_a - on_b);
            apart += glm::length(on_a - far);
            ++samples;
          }
        }
  across /= samples;
  apart /= samples;
  EXPECT_LT(across, 0.25 * apart) << "mean colour step across edges " << across
                                  << " against " << apart << " a few degrees apart";
}

}  // namespace
}  // namespace zs
