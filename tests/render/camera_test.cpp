// render/camera on non-square images against docs/architecture.md §4 written out again here:
// the rays through the edge midpoints span the vertical fov and the horizontal one it implies
// (tan(hfov/2) = tan(fov/2)·W/H), every pixel centre's ray is the §4 formula, and the
// orthographic window is `height` tall and height·W/H wide. Wide and tall images both, so an
// aspect ratio turned upside down (H/W) or applied to the wrong axis cannot pass.
#include "render/camera.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

namespace zs {
namespace {

CameraDesc tilted_camera() {
  CameraDesc c;
  c.eye = {1.5, 2, 5};
  c.target = {-0.5, 0.3, 0.2};
  c.up = {0.1, 1, 0};
  c.fov = 35;
  return c;
}

double angle_between(const glm::dvec3& a, const glm::dvec3& b) {
  return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0));
}

/// §4 for pixel position (px, py): d = normalize(fx·u + fy·v − w) (perspective).
glm::dvec3 section4_direction(const CameraDesc& c, int W, int H, double px, double py) {
  const glm::dvec3 w = glm::normalize(c.eye - c.target);
  const glm::dvec3 u = glm::normalize(glm::cross(c.up, w));
  const glm::dvec3 v = glm::cross(w, u);
  const double t = std::tan(c.fov * M_PI / 360);
  const double fx = (2 * px / W - 1) * t * W / H;
  const double fy = (1 - 2 * py / H) * t;
  return glm::normalize(fx * u + fy * v - w);
}

class NonSquareCamera : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(NonSquareCamera, EdgeRaysSpanTheVerticalFovAndTheHorizontalItImplies) {
  const auto [W, H] = GetParam();
  const CameraDesc desc = tilted_camera();
  const Camera camera(desc, W, H);
  const glm::dvec3 forward = desc.target - desc.eye;
  const double half_v = desc.fov * M_PI / 360;
  const double half_h = std::atan(std::tan(half_v) * W / H);
  // The image centre looks at the target; the edge midpoints are half a fov off it.
  EXPECT_LT(glm::length(camera.ray(W / 2.0, H / 2.0).direction - glm::normalize(forward)), 1e-15);
  EXPECT_NEAR(angle_between(camera.ray(W / 2.0, 0).direction, forward), half_v, 1e-12);
  EXPECT_NEAR(angle_between(camera.ray(W / 2.0, H).direction, forward), half_v, 1e-12);
  EXPECT_NEAR(angle_between(camera.ray(0, H / 2.0).direction, forward), half_h, 1e-12);
  EXPECT_NEAR(angle_between(camera.ray(W, H / 2.0).direction, forward), half_h, 1e-12);
  // Left is left: the ray through the left edge points against u = up × w.
  const glm::dvec3 u = glm::cross(desc.up, desc.eye - desc.target);
  EXPECT_LT(glm::dot(camera.ray(0, H / 2.0).direction, u), 0);
  EXPECT_GT(glm::dot(camera.ray(W / 2.0, 0).direction, desc.up), glm::dot(glm::normalize(forward), desc.up));
}

TEST_P(NonSquareCamera, EveryPixelCentreFollowsSection4) {
  const auto [W, H] = GetParam();
  const CameraDesc desc = tilted_camera();
  const Camera camera(desc, W, H);
  for (int j = 0; j < H; ++j)
    for (int i = 0; i < W; ++i) {
      const CameraRay r = camera.ray(i + 0.5, j + 0.5);
      const glm::dvec3 d = section4_direction(desc, W, H, i + 0.5, j + 0.5);
      ASSERT_EQ(r.origin, desc.eye);
      ASSERT_LT(glm::length(r.direction - d), 1e-14) << i << "," << j;
    }
}

TEST_P(NonSquareCamera, OrthographicWindowIsHeightTallAndAspectWide) {
  const auto [W, H] = GetParam();
  CameraDesc desc = tilted_camera();
  desc.orthographic = true;
  desc.height = 3;
  const Camera camera(desc, W, H);
  const glm::dvec3 w = glm::normalize(desc.eye - desc.target);
  // Opposite edge midpoints are `height` apart vertically and height·W/H horizontally, every
  // ray parallel to −w.
  EXPECT_NEAR(glm::length(camera.ray(W / 2.0, 0).origin - camera.ray(W / 2.0, H).origin), 3, 1e-12);
  EXPECT_NEAR(glm::length(camera.ray(0, H / 2.0).origin - camera.ray(W, H / 2.0).origin),
              3.0 * W / H, 1e-12);
  EXPECT_LT(glm::length(camera.ray(0.5, H - 0.5).direction + w), 1e-15);
  EXPECT_LT(glm::length(camera.ray(W / 2.0, H / 2.0).origin - desc.eye), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(WideAndTall, NonSquareCamera,
                         ::testing::Values(std::pair{160, 48}, std::pair{36, 100}),
                         [](const auto& test) {
                           return std::to_string(test.param.first) + "x" + std::to_string(test.param.second);
                         });

/// Camera::rays, a packet's rays lane by lane in vector registers, gives ray()'s bits for every
/// lane and every lane count: perspective, a stereo eye's shifted window and orthographic, at
/// positions that are not pixel centres.
TEST(CameraRays, ABlockOfLanesHasTheBitsOfOneRayAtATime) {
  const CameraDesc perspective = tilted_camera();
  CameraDesc orthographic = perspective;
  orthographic.orthographic = true;
  orthographic.height = 2.5;
  const Camera cameras[] = {Camera(perspective, 173, 91), Camera(perspective, 173, 91, 0.3, 4.0),
                            Camera(orthographic, 64, 128)};
  auto bits = [](double a) { return std::bit_cast<uint64_t>(a); };
  int compared = 0;
  for (const Camera& camera : cameras)
    for (int n = 1; n <= 8; ++n)
      for (int start = 0; start < 40; ++start) {
        double px[8], py[8], o[3][8], d[3][8];
        for (int k = 0; k < n; ++k) {
          px[k] = 0.37 * (start * 8 + k) + 0.125 * k;
          py[k] = 90.0 - 0.61 * start - 0.3 * k;
        }
        camera.rays(px, py, n, o[0], o[1], o[2], d[0], d[1], d[2]);
        for (int k = 0; k < n; ++k) {
          const CameraRay r = camera.ray(px[k], py[k]);
          for (int c = 0; c < 3; ++c) {
            ASSERT_EQ(bits(o[c][k]), bits(r.origin[c])) << n << " " << start << " " << k;
            ASSERT_EQ(bits(d[c][k]), bits(r.direction[c])) << n << " " << start << " " << k;
          }
          ++compared;
        }
      }
  EXPECT_EQ(compared, 3 * 40 * 36);
}

}  // namespace
}  // namespace zs
