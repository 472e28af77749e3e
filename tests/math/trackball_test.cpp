// math/trackball against what it must be, written out here again: the trackball point on the
// sphere and the hyperbolic sheet (C¹ where they meet), the rotation against GLM's own
// axis–angle matrices (glm::angleAxis, glm::rotate), a quarter arc is 90° about y, no motion is
// the identity, and tiny drags, drags far off the ball and opposite points stay finite,
// orthonormal (RᵀR = I, det 1) and carry one trackball point onto the other.
#include "math/trackball.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/matrix.hpp>
#include <gtest/gtest.h>

#include "../support/random.h"

namespace zs {
namespace {

/// The trackball point again, by the course notes' formula.
glm::dvec3 ball(glm::dvec2 p, double r) {
  const double d = std::hypot(p.x, p.y);
  if (d * d <= r * r / 2) return {p.x, p.y, std::sqrt(r * r - d * d)};
  return {p.x, p.y, r * r / (2 * d)};
}

void expect_orthonormal(const glm::dmat3& m, double eps = 1e-13) {
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) {
      ASSERT_TRUE(std::isfinite(m[c][r])) << "column " << c << " row " << r;
      EXPECT_NEAR(glm::dot(m[c], m[r]), c == r ? 1.0 : 0.0, eps) << c << "," << r;
    }
  EXPECT_NEAR(glm::determinant(m), 1.0, eps);
}

void expect_near(const glm::dvec3& got, const glm::dvec3& want, double eps) {
  EXPECT_NEAR(got.x, want.x, eps);
  EXPECT_NEAR(got.y, want.y, eps);
  EXPECT_NEAR(got.z, want.z, eps);
}

void expect_near(const glm::dmat3& got, const glm::dmat3& want, double eps) {
  for (int c = 0; c < 3; ++c) expect_near(got[c], want[c], eps);
}

TEST(Trackball, PointsOnTheSphereInsideAndOnTheSheetOutside) {
  expect_near(trackball_point({0, 0}, 2), {0, 0, 2}, 0);
  expect_near(trackball_point({0.6, 0.8}, 2), {0.6, 0.8, std::sqrt(3.0)}, 1e-15);
  // Off the ball: z = r²/(2d).
  expect_near(trackball_point({3, 4}, 2), {3, 4, 4.0 / 10}, 1e-15);
  // Where they meet (d² = r²/2) both give r/√2, with the same slope dz/dd = −1.
  const double r = 1.5, d = r / std::sqrt(2.0), h = 1e-7;
  const double inside = trackball_point({d - h, 0}, r).z, outside = trackball_point({d + h, 0}, r).z;
  EXPECT_NEAR(trackball_point({d, 0}, r).z, r / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR((outside - inside) / (2 * h), -1.0, 1e-6);
}

TEST(Trackball, RotationIsGlmAxisAngleOfTheTwoBallPoints) {
  testing_support::Random random(17);
  for (int k = 0; k < 200; ++k) {
    const double r = random.uniform(0.5, 2.0);
    const glm::dvec2 a{random.uniform(-2, 2), random.uniform(-2, 2)};
    const glm::dvec2 b{random.uniform(-2, 2), random.uniform(-2, 2)};
    const glm::dvec3 pa = glm::normalize(ball(a, r)), pb = glm::normalize(ball(b, r));
    const glm::dvec3 axis = glm::normalize(glm::cross(pa, pb));
    const double angle = std::acos(glm::clamp(glm::dot(pa, pb), -1.0, 1.0));
    const glm::dmat3 got = trackball_rotation(a, b, r);
    expect_near(got, glm::mat3_cast(glm::angleAxis(angle, axis)), 1e-12);
    expect_near(got, glm::dmat3(glm::rotate(glm::dmat4(1.0), angle, axis)), 1e-12);
    expect_near(got * pa, pb, 1e-12);
    expect_orthonormal(got);
  }
}

TEST(Trackball, QuarterArcIsNinetyDegreesAboutY) {
  // From (−r/√2, 0) to (r/√2, 0): the ball points (∓1, 0, 1)/√2, 90° apart, axis +y.
  const double r = 1.25, s = r / std::sqrt(2.0);
  const glm::dmat3 m = trackball_rotation({-s, 0}, {s, 0}, r);
  EXPECT_NEAR(std::acos((m[0][0] + m[1][1] + m[2][2] - 1) / 2), M_PI / 2, 1e-14);
  expect_near(m * glm::dvec3(0, 0, 1), {1, 0, 0}, 1e-15);
  expect_near(m * glm::dvec3(0, 1, 0), {0, 1, 0}, 1e-15);
  expect_near(m * glm::dvec3(1, 0, 0), {0, 0, -1}, 1e-15);
}

TEST(Trackball, NoMotionIsTheIdentity) {
  for (const glm::dvec2 p : {glm::dvec2(0, 0), glm::dvec2(0.3, -0.2), glm::dvec2(5, 7),
                             glm::dvec2(-1e9, 1e9)})
    EXPECT_EQ(trackball_rotation(p, p), glm::dmat3(1.0)) << p.x << "," << p.y;
}

TEST(Trackball, TinyDragsStayOrthonormalAndNearTheIdentity) {
  for (const double step : {1e-6, 1e-9, 1e-12, 1e-15, 1e-300}) {
    const glm::dvec2 a{0.3, 0.2}, b{0.3 + step, 0.2 - step};
    const glm::dmat3 m = trackball_rotation(a, b);
    expect_orthonormal(m);
    expect_near(m, glm::dmat3(1.0), 1e-5);
    expect_near(m * glm::normalize(ball(a, 1)), glm::normalize(ball(b, 1)), 1e-14);
  }
}

TEST(Trackball, DragsFarOffTheBallKeepTurning) {
  // Both points on the hyperbolic sheet: the rotation still takes one onto the other.
  const glm::dvec2 a{3, 0.5}, b{-0.5, 4};
  const glm::dmat3 m = trackball_rotation(a, b);
  expect_orthonormal(m);
  expect_near(m * glm::normalize(ball(a, 1)), glm::normalize(ball(b, 1)), 1e-14);
  // Dragging out along a ray from the centre turns about an axis in the screen plane, less and
  // less the further out (the sheet flattens towards z = 0, the arc towards 90° − 45°).
  const double angle_near = std::acos(glm::dot(trackball_rotation({1, 0}, {2, 0})[2], {0, 0, 1}));
  const double angle_far = std::acos(glm::dot(trackball_rotation({1e3, 0}, {2e3, 0})[2], {0, 0, 1}));
  EXPECT_GT(angle_near, angle_far);
  EXPECT_GT(angle_far, 0);
}

TEST(Trackball, OppositePointsAreFiniteAndOrthonormal) {
  for (const double far : {1e8, 1e150, 1e300}) {
    for (const glm::dvec2 dir : {glm::dvec2(1, 0), glm::dvec2(0, 1), glm::dvec2(0.6, -0.8)}) {
      const glm::dvec2 a = far * dir, b = -far * dir;
      const glm::dmat3 m = trackball_rotation(a, b);
      expect_orthonormal(m, 1e-12);
      // Nearly opposite ball points: the half turn takes one onto the other.
      const glm::dvec3 pa = glm::dvec3(dir, 0), pb = -pa;
      expect_near(m * pa, pb, 1e-7);
    }
  }
}

}  // namespace
}  // namespace zs
