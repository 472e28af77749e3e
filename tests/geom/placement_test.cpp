// Placement (world → object for the per-hit path) against the plain dmat4 product, bit for bit:
// the identity's shortcut (also for glm::inverse of the identity, which has −0 entries) must give
// what the 16 multiplications give on ±0, subnormals and huge values, and on inf and NaN.
#include "geom/placement.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <glm/matrix.hpp>

#include "math/transform.h"

namespace zs {
namespace {

bool same(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b);
}

double pick(std::mt19937_64& rng) {
  const double inf = std::numeric_limits<double>::infinity();
  const double special[] = {0.0, -0.0, 1.0, -1.0, inf, -inf, std::nan(""),
                            std::numeric_limits<double>::denorm_min(), -1e-310,
                            std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest()};
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  return rng() % 3 == 0 ? special[rng() % std::size(special)] : u(rng);
}

void expect_matches_product(const glm::dmat4& m, bool identity) {
  const Placement placement(m);
  EXPECT_EQ(placement.identity(), identity);
  std::mt19937_64 rng(identity ? 1 : 2);
  int zeros = 0, non_finite = 0;
  for (int i = 0; i < 20000; ++i) {
    const glm::dvec3 p(pick(rng), pick(rng), pick(rng));
    const glm::dvec3 point = placement.point(p), vector = placement.vector(p);
    const glm::dvec3 want_point(m * glm::dvec4(p, 1.0)), want_vector(m * glm::dvec4(p, 0.0));
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_TRUE(same(point[axis], want_point[axis])) << p.x << " " << p.y << " " << p.z;
      EXPECT_TRUE(same(vector[axis], want_vector[axis])) << p.x << " " << p.y << " " << p.z;
      zeros += p[axis] == 0 && std::signbit(p[axis]);
      non_finite += !std::isfinite(p[axis]);
    }
  }
  EXPECT_GT(zeros, 100);  // −0 coordinates were tried (the shortcut turns them into +0)
  EXPECT_GT(non_finite, 100);
}

TEST(Placement, IdentityShortcutGivesTheProductsBits) {
  expect_matches_product(glm::dmat4(1.0), true);
  expect_matches_product(glm::inverse(glm::dmat4(1.0)), true);  // −0 entries
  EXPECT_TRUE(same(Placement(glm::dmat4(1.0)).point({-0.0, 1, 2}).x, 0.0));  // −0 + 0 = +0
  EXPECT_TRUE(std::isnan(Placement(glm::dmat4(1.0)).point({1, INFINITY, 2}).x));  // 0·inf
}

TEST(Placement, IdentityShortcutUnderDenormalsAreZero) {
  // Render threads run with FTZ and DAZ (set_embree_thread_state): there the product reads a
  // subnormal coordinate as 0, so the shortcut must not return it unchanged.
  const unsigned saved = _mm_getcsr();
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  const glm::dvec3 d(-1e-310, 0.6, 0.8);
  const glm::dvec3 shortcut = Placement(glm::inverse(glm::dmat4(1.0))).vector(d);
  const glm::dvec3 product(glm::inverse(glm::dmat4(1.0)) * glm::dvec4(d, 0.0));
  expect_matches_product(glm::dmat4(1.0), true);
  expect_matches_product(glm::inverse(glm::dmat4(1.0)), true);
  _mm_setcsr(saved);
  for (int axis = 0; axis < 3; ++axis) EXPECT_TRUE(same(shortcut[axis], product[axis])) << axis;
}

TEST(Placement, OtherMatricesTakeTheProduct) {
  expect_matches_product(translation({1, -2, 3}) * rotation({1, 1, 0}, 30), false);
  glm::dmat4 nearly(1.0);
  nearly[1][0] = 1e-300;  // no identity: 1e-300·y is no zero
  expect_matches_product(nearly, false);
}

}  // namespace
}  // namespace zs
