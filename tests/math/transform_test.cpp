// math/transform against matrices and facts written out by hand: where a translation, a scale
// and a rotation send points and directions, Rodrigues' rotation against the textbook matrices
// about the axes and the 3-cycle about (1, 1, 1), from_rows' row order, and the normal matrix
// judged by what it is for — a transformed normal stays perpendicular to the transformed surface.
#include "math/transform.h"

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <gtest/gtest.h>

namespace zs {
namespace {

constexpr double kEps = 1e-14;

void expect_near(const glm::dvec3& got, const glm::dvec3& want, double eps = kEps) {
  EXPECT_NEAR(got.x, want.x, eps);
  EXPECT_NEAR(got.y, want.y, eps);
  EXPECT_NEAR(got.z, want.z, eps);
}

glm::dvec3 point(const glm::dmat4& m, const glm::dvec3& p) { return glm::dvec3(m * glm::dvec4(p, 1)); }
glm::dvec3 vector(const glm::dmat4& m, const glm::dvec3& v) { return glm::dvec3(m * glm::dvec4(v, 0)); }

TEST(Transform, TranslationMovesPointsNotDirections) {
  const glm::dmat4 m = translation({1, -2, 3});
  expect_near(point(m, {0.5, 0.25, -4}), {1.5, -1.75, -1});
  expect_near(vector(m, {0.5, 0.25, -4}), {0.5, 0.25, -4});
}

TEST(Transform, ScalingScalesEachAxis) {
  const glm::dmat4 m = scaling({2, 3, -0.5});
  expect_near(point(m, {1, 1, 1}), {2, 3, -0.5});
  expect_near(point(m, {-0.5, 2, 4}), {-1, 6, -2});
}

TEST(Transform, RotationMatchesTheTextbookMatricesAboutTheAxes) {
  // Right-handed: +90° about z takes x to y, about x takes y to z, about y takes z to x.
  expect_near(vector(rotation({0, 0, 1}, 90), {1, 0, 0}), {0, 1, 0});
  expect_near(vector(rotation({1, 0, 0}, 90), {0, 1, 0}), {0, 0, 1});
  expect_near(vector(rotation({0, 1, 0}, 90), {0, 0, 1}), {1, 0, 0});
  // R_x(θ) = [[1, 0, 0], [0, c, −s], [0, s, c]] for θ = 30°, row by row; the axis's length and
  // sign of scale do not matter, only its direction.
  const double c = std::sqrt(3.0) / 2, s = 0.5;
  const double rows[4][4] = {{1, 0, 0, 0}, {0, c, -s, 0}, {0, s, c, 0}, {0, 0, 0, 1}};
  const glm::dmat4 expected = from_rows(rows), got = rotation({7, 0, 0}, 30);
  for (int col = 0; col < 4; ++col)
    for (int row = 0; row < 4; ++row) EXPECT_NEAR(got[col][row], expected[col][row], kEps) << row << "," << col;
}

TEST(Transform, RotationAboutTheDiagonalCyclesTheAxes) {
  // 120° about (1, 1, 1) permutes x → y → z → x.
  const glm::dmat4 r = rotation({1, 1, 1}, 120);
  expect_near(vector(r, {1, 0, 0}), {0, 1, 0});
  expect_near(vector(r, {0, 1, 0}), {0, 0, 1});
  expect_near(vector(r, {0, 0, 1}), {1, 0, 0});
  // Any rotation: the axis stays, lengths stay, the determinant is +1, angles add.
  const glm::dvec3 axis(0.3, -1.2, 0.7);
  const glm::dmat4 a = rotation(axis, 47), b = rotation(axis, -112), ab = rotation(axis, -65);
  expect_near(vector(a, axis), axis);
  EXPECT_NEAR(glm::length(vector(a, {0.2, 0.9, -1.4})), glm::length(glm::dvec3(0.2, 0.9, -1.4)), kEps);
  EXPECT_NEAR(glm::determinant(glm::dmat3(a)), 1, kEps);
  for (int col = 0; col < 4; ++col)
    for (int row = 0; row < 4; ++row) EXPECT_NEAR((a * b)[col][row], ab[col][row], kEps);
}

TEST(Transform, FromRowsReadsRowsAsScenesWriteThem) {
  // The last column of the rows is the translation; row i, column j is (M e_j)_i.
  const double rows[4][4] = {{1, 2, 3, 10}, {4, 5, 6, 20}, {7, 8, 9, 30}, {0, 0, 0, 1}};
  const glm::dmat4 m = from_rows(rows);
  expect_near(point(m, {0, 0, 0}), {10, 20, 30});
  expect_near(vector(m, {1, 0, 0}), {1, 4, 7});
  expect_near(vector(m, {0, 0, 1}), {3, 6, 9});
}

TEST(Transform, NormalMatrixKeepsNormalsPerpendicularUnderShearAndUnevenScale) {
  // A placement that neither a pure rotation nor a diagonal scale is: a shear, an uneven scale,
  // a rotation and a translation. For a plane with tangents t1, t2 and normal n = t1 × t2, the
  // placed plane has tangents M t1, M t2; the placed normal must be perpendicular to both and
  // on the same side. M itself or M⁻¹ without the transpose fail this (the shear sees to it).
  const double shear[4][4] = {{1, 0.8, 0, 0}, {0, 1, 0, 0}, {0.3, 0, 1, 0}, {0, 0, 0, 1}};
  const glm::dmat4 m = translation({5, -1, 2}) * rotation({1, 2, -0.5}, 35) *
                       scaling({3, 0.5, 1.5}) * from_rows(shear);
  const glm::dmat3 n_to_world = normal_matrix(m);
  for (const auto& [t1, t2] : {std::pair{glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0)},
                               std::pair{glm::dvec3(0.4, -1, 0.2), glm::dvec3(1, 1, 1)},
                               std::pair{glm::dvec3(0, 0.6, -0.8), glm::dvec3(2, 0.1, 0)}}) {
    const glm::dvec3 n = glm::cross(t1, t2);
    const glm::dvec3 placed = glm::normalize(n_to_world * n);
    const glm::dvec3 expected = glm::normalize(glm::cross(vector(m, t1), vector(m, t2)));
    // det(M) > 0 here, so M t1 × M t2 points the way the placed n must.
    expect_near(placed, expected, 1e-12);
  }
  // For a rotation the normal matrix is the rotation itself.
  const glm::dmat4 r = rotation({0.2, 1, 0.4}, 73);
  const glm::dmat3 nr = normal_matrix(r);
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row) EXPECT_NEAR(nr[col][row], r[col][row], kEps);
}

}  // namespace
}  // namespace zs
