// The line-pencil restriction (roots/pencil) against the per-ray Jet restriction it replaces, on
// shadow rays toward point lights at several distances and along directional lights, through an
// affine object transform: the same polynomial coefficients as the Jet's, and as a long-double
// restriction of the multiplied-out polynomial (expr/expand), to 2e-11 of their magnitude (the
// pencil's worst, measured: ≤ 5e-13 up to degree 6, 1e-11 on the Chmutov octic with a light two
// radii away; the Jet's own error is ≤ 1e-14), and the same any-root answers from the Sturm
// strategy. Lights 1.05 … 1.5 radii away get tiled pencils (2×2 … 4×4 fits) held to the same
// bound (measured: ≤ 5e-12 on the octic, ≤ 3e-13 up to degree 7). And what the pencil refuses
// to serve. The pencil's sums in vector lanes (roots/pencil_sum) against the same sums one
// coefficient at a time, to the bit, on every Highway target this CPU runs; and so are many
// lines restricted at once, and many lines located at once.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>
#include <gtest/gtest.h>

#include "roots/pencil.h"
#include "roots/pencil_sum.h"
#include "roots/polynomial.h"
#include "expr/expand.h"
#include "hwy/targets.h"
#include "../support/hwy_targets.h"

namespace zs {
namespace {

struct Surface {
  const char* name;
  const char* equation;
};

const Surface surfaces[] = {
    {"sphere", "x^2 + y^2 + z^2 - 1.2"},
    {"cayley3", "-5*(x^2*y + x^2*z + y^2*x + y^2*z + z^2*y + z^2*x) + 2*(x*y + x*z + y*z)"},
    {"kummer4", "(x^2 + y^2 + z^2 - 1.69)^2 - 3.0710659898477157*(1 - z - sqrt(2)*x)*(1 - z + sqrt(2)*x)*(1 + z + sqrt(2)*y)*(1 + z - sqrt(2)*y)"},
    {"barth6", "4*(2.618*x^2 - y^2)*(2.618*y^2 - z^2)*(2.618*z^2 - x^2) - 4.236*(x^2 + y^2 + z^2 - 1)^2"},
    {"septic7", "x^7 - 21*x^5*y^2 + 35*x^3*y^4 - 7*x*y^6 + 2*(x^2 + y^2 + z^2)^3 - 3*z^2 - 2"},
    {"chmutov8", "(128*x^8 - 256*x^6 + 160*x^4 - 32*x^2 + 1) + (128*y^8 - 256*y^6 + 160*y^4 - 32*y^2 + 1) + (128*z^8 - 256*z^6 + 160*z^4 - 32*z^2 + 1) + 1"},
};

/// A light: a point at `distance` bounds radii from the centre, or a direction.
struct LightCase {
  const char* name;
  bool directional;
  double distance;  ///< in bounds radii (point lights)
};

const LightCase lights[] = {
    {"point_grazing", false, 1.05}, {"point_closest", false, 1.1}, {"point_1_2", false, 1.2},
    {"point_labs", false, 1.28},    {"point_close", false, 1.4},   {"point_1_5", false, 1.5},
    {"point_near", false, 2.0},       {"point", false, 3.5},
    {"point_far", false, 40.0},  {"point_very_far", false, 1e4}, {"directional", true, 0.0},
};

/// An affine world_from_object: rotation, non-uniform scale, translation far from the origin.
glm::dmat4 placement() {
  glm::dmat4 m = glm::translate(glm::dmat4(1.0), glm::dvec3(30, -12, 7));
  m = glm::rotate(m, 0.7, glm::normalize(glm::dvec3(1, 2, -0.5)));
  return glm::scale(m, glm::dvec3(1.3, 0.8, 2.1));
}

/// [t_in, t_out] ∩ [0, t_max] of o + t·d in the ball of `radius` about the origin.
bool clip_ball(const glm::dvec3& o, const glm::dvec3& d, double radius, double t_max,
               double& t_in, double& t_out) {
  const double a = glm::dot(d, d), b = glm::dot(o, d), c = glm::dot(o, o) - radius * radius;
  const double disc = b * b - a * c;
  if (disc <= 0) return false;
  t_in = std::max(0.0, (-b - std::sqrt(disc)) / a);
  t_out = std::min(t_max, (-b + std::sqrt(disc)) / a);
  return t_in < t_out;
}

using Param = std::tuple<Surface, LightCase>;
class Pencil : public ::testing::TestWithParam<Param> {};

TEST_P(Pencil, SameCoefficientsAndShadowsAsTheJetRestriction) {
  const auto& [surface, light] = GetParam();
  const double radius = 1.8;
  const expr::Tape f = expr::compile(surface.equation, SourceLoc{"test", 1, 1});
  const glm::dmat4 world_from_object = placement();
  const glm::dmat4 object_from_world = glm::inverse(world_from_object);
  // The light `distance` radii from the centre in object space, and where that is in the world.
  const glm::dvec3 toward_o = glm::normalize(glm::dvec3(0.6, 0.8, 0.7));
  const glm::dvec3 light_w(world_from_object * glm::dvec4(light.distance * radius * toward_o, 1));
  const glm::dvec3 toward = glm::normalize(glm::dvec3(world_from_object * glm::dvec4(toward_o, 0)));
  const glm::dvec3 at = light.directional ? glm::dvec3(object_from_world * glm::dvec4(toward, 0))
                                          : glm::dvec3(object_from_world * glm::dvec4(light_w, 1));
  EvalStats build;
  const LinePencil pencil(f, glm::dvec3(-radius), glm::dvec3(radius), radius,
                          light.directional ? LinePencil::Kind::direction : LinePencil::Kind::point,
                          at, build);
  // The ball seen from D projects to a disc r·D/√(D² − r²) wide. A pencil whose rounding that
  // spread would amplify more than max_amplification was refused by the single fit; now it
  // splits the disc into tiles, each within tile_shrink of the single fit's half-width bound —
  // always for a light 1.2 … 1.5 radii away, up to degree 8 — or refuses when that takes more
  // than max_tiles_per_side per side (the octic and sextic at 1.05 radii).
  const double spread = light.directional ? 1 : light.distance / std::sqrt(light.distance * light.distance - 1);
  const double reach = std::pow(LinePencil::max_amplification, 1.0 / f.degree());
  const bool single = spread <= reach * (1 + 1e-9);
  const double needed = spread / (LinePencil::tile_shrink * reach);  // tiles per side, fractional
  EXPECT_EQ(pencil.valid(), single || needed <= LinePencil::max_tiles_per_side);
  if (light.distance >= 1.2 && light.distance <= 1.5) {
    ASSERT_TRUE(pencil.valid());
  }
  if (!pencil.valid()) return;
  const int tiles = pencil.tiles();
  EXPECT_EQ(tiles == 1, single);
  EXPECT_LE(tiles, LinePencil::max_tiles_per_side);
  if (!single) {  // the fewest tiles within the bound
    EXPECT_GE(tiles, needed * (1 - 1e-9));
    EXPECT_LT(tiles - 1, needed * (1 - 1e-9));
  }
  EXPECT_EQ(build.evals, static_cast<uint64_t>(tiles * tiles * (f.degree() + 1) * (f.degree() + 1)));

  const SturmFinder sturm(PolynomialOptions{1e-9, 60});
  std::mt19937_64 random(23);
  std::uniform_real_distribution<double> coordinate(-radius, radius);
  int rays = 0, blocked = 0;
  double worst = 0, worst_jet = 0, worst_pencil = 0;
  const auto monomials = expr::expand_polynomial(f);
  ASSERT_TRUE(monomials);
  for (int n = 0; n < 3000; ++n) {
    // A shadow ray as render/phong casts it: from a world point toward the light, unit length.
    const glm::dvec3 x(coordinate(random), coordinate(random), coordinate(random));
    if (glm::dot(x, x) > radius * radius) continue;
    const glm::dvec3 p(world_from_object * glm::dvec4(x, 1));
    glm::dvec3 to_light = light.directional ? toward : light_w - p;
    const double distance = light.directional ? INFINITY : glm::length(to_light);
    to_light = glm::normalize(to_light);
    // Into object space and clipped, as ImplicitObject::local_query does.
    const glm::dvec3 lo(object_from_world * glm::dvec4(p, 1));
    const glm::dvec3 ld(object_from_world * glm::dvec4(to_light, 0));
    double t_in, t_out;
    if (!clip_ball(lo, ld, radius, distance, t_in, t_out)) continue;
    ++rays;
    RayQuery q;
    q.field = &f;
    q.origin = lo + t_in * ld;
    q.direction = ld;
    q.t1 = t_out - t_in;
    EvalStats s;
    const auto jet = restrict_to_ray(q, s);
    ASSERT_TRUE(jet);
    RayPolynomial got;
    ASSERT_TRUE(pencil.restrict(q, got)) << surface.name << " ray " << n;
    EXPECT_EQ(got.t0, jet->t0);
    EXPECT_EQ(got.span, jet->span);
    double magnitude = 0;
    for (int k = 0; k <= f.degree(); ++k) magnitude += std::abs(jet->c[static_cast<size_t>(k)]);
    {
      // The reference: g(s) = f(origin + s·t1·direction) from the monomials in long double.
      const int N = f.degree();
      std::vector<long double> ref(static_cast<size_t>(N + 1), 0.0L);
      const long double o[3] = {q.origin.x, q.origin.y, q.origin.z};
      const long double dd[3] = {q.t1 * static_cast<long double>(q.direction.x),
                                 q.t1 * static_cast<long double>(q.direction.y),
                                 q.t1 * static_cast<long double>(q.direction.z)};
      for (const auto& m : *monomials) {
        std::vector<long double> acc(static_cast<size_t>(N + 1), 0.0L);
        acc[0] = m.c;
        const int pw[3] = {m.i, m.j, m.k};
        for (int a = 0; a < 3; ++a)
          for (int e = 0; e < pw[a]; ++e) {  // acc ·= (o_a + s·dd_a)
            for (size_t k = static_cast<size_t>(N); k >= 1; --k) acc[k] = acc[k] * o[a] + acc[k - 1] * dd[a];
            acc[0] *= o[a];
          }
        for (size_t k = 0; k <= static_cast<size_t>(N); ++k) ref[k] += acc[k];
      }
      for (int k = 0; k <= N; ++k) {
        const auto K = static_cast<size_t>(k);
        worst_jet = std::max(worst_jet, static_cast<double>(std::abs(jet->c[K] - ref[K])) / magnitude);
        worst_pencil = std::max(worst_pencil, static_cast<double>(std::abs(got.c[K] - ref[K])) / magnitude);
      }
    }
    for (int k = 0; k <= f.degree(); ++k) {
      const double e = std::abs(got.c[static_cast<size_t>(k)] - jet->c[static_cast<size_t>(k)]) / magnitude;
      worst = std::max(worst, e);
      EXPECT_LE(e, 2e-11) << surface.name << " " << light.name << " ray " << n << " k=" << k;
    }
    // The same shadow through the strategy, with the polynomial handed over.
    RayQuery handed = q;
    handed.polynomial = &got;
    EvalStats s1, s2;
    const bool expected = sturm.any_root(q, s1);
    EXPECT_EQ(sturm.any_root(handed, s2), expected) << surface.name << " " << light.name << " ray " << n;
    EXPECT_EQ(s2.evals, 0u);
    blocked += expected;
  }
  EXPECT_GT(rays, 1000);
  EXPECT_GT(blocked, 50);
  EXPECT_LE(worst_pencil, 2e-11);
  EXPECT_LE(worst_jet, 1e-13);  // the reference is sound
  RecordProperty("worst_relative_coefficient_error", std::to_string(worst));
  std::printf("%s %s (%d² tiles): worst coefficient error against the Jet %.1e, against long double: "
              "pencil %.1e, Jet %.1e (%d rays)\n",
              surface.name, light.name, tiles, worst, worst_pencil, worst_jet, rays);
}

INSTANTIATE_TEST_SUITE_P(SurfacesAndLights, Pencil,
                         ::testing::Combine(::testing::ValuesIn(surfaces), ::testing::ValuesIn(lights)),
                         [](const auto& test) {
                           return std::string(std::get<0>(test.param).name) + "_" +
                                  std::get<1>(test.param).name;
                         });

TEST(PencilSums, EveryCoefficientInLanesGivesTheOneAtATimeBits) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> coefficient(-3, 3), chebyshev(-1, 1);
  for (int64_t target : testing_support::hwy_targets()) {
    hwy::SetSupportedTargetsForTest(target);
    SCOPED_TRACE(hwy::TargetName(target));
    for (int n = 1; n <= RayPolynomial::max_degree; ++n)
      for (int trial = 0; trial < 20; ++trial) {
        const int lanes = pencil_lanes(n);
        ASSERT_GE(lanes, n + 1);
        ASSERT_EQ(lanes % 8, 0);
        std::vector<double> t(static_cast<size_t>((n + 1) * (n + 2) / 2 * lanes));
        for (double& v : t) v = coefficient(rng);
        double tu[RayPolynomial::max_degree + 1], tv[RayPolynomial::max_degree + 1];
        for (int i = 0; i <= n; ++i) tu[i] = chebyshev(rng), tv[i] = chebyshev(rng);
        std::vector<double> sums(static_cast<size_t>(lanes));
        pencil_sums(t.data(), n, tu, tv, sums.data());
        for (int k = 0; k < lanes; ++k) {
          double s = 0;
          size_t term = 0;
          for (int i = 0; i <= n; ++i) {
            double row = 0;
            for (int j = 0; j <= n - i; ++j, ++term) row += t[term * static_cast<size_t>(lanes) + static_cast<size_t>(k)] * tv[j];
            s += row * tu[i];
          }
          EXPECT_EQ(std::bit_cast<uint64_t>(sums[static_cast<size_t>(k)]), std::bit_cast<uint64_t>(s))
              << "n " << n << " k " << k;
        }
      }
  }
  hwy::SetSupportedTargetsForTest(0);
}

TEST(Pencil, ManyLinesAtOnceHaveTheOneAtATimeBits) {
  // restrict_many (the lines of a tile in vector lanes, roots/pencil_sum's pencil_lines) against
  // restrict for each query alone: the same answer and the same bits of every coefficient, the
  // degree after trimming, t0 and span. Batches of 1 … 8 lines mix queries on the pencil with
  // ones off it, with an empty span and past the fitted rectangle; pencils of one fit and of
  // tiles, from degree 2 to 12 (one vector of coefficients, and two), on every Highway target.
  struct Case {
    const char* equation;
    LinePencil::Kind kind;
    glm::dvec3 at;
  };
  const Case cases[] = {
      {"x^2 + y^2 + z^2 - 1.2", LinePencil::Kind::point, {0.3, 0.2, 6}},
      {"x^2 + y^2 + z^2 - 1.2", LinePencil::Kind::point, {0, 0, 1.05}},  // 3×3 tiles
      {surfaces[2].equation, LinePencil::Kind::point, {4, 3, 5}},
      {surfaces[2].equation, LinePencil::Kind::direction, glm::normalize(glm::dvec3(1, -2, 0.5))},
      {surfaces[3].equation, LinePencil::Kind::point, {1.9, 0.2, -0.4}},
      {surfaces[5].equation, LinePencil::Kind::point, {0, 0, 1.6}},  // 2×2 tiles
      {"(x^2 + y^2 + z^2)^6 - 3*x^4*y^4*z^4 + x*y*z - 1", LinePencil::Kind::point, {3, -2, 4}},
      {"x + 2*y - z + 0.3", LinePencil::Kind::point, {3, -2, 4}},  // degree 1: the generic loop
  };
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> inside(-1, 1), unit(0, 1);
  int served = 0, refused = 0;
  for (int64_t target : testing_support::hwy_targets()) {
    hwy::SetSupportedTargetsForTest(target);
    SCOPED_TRACE(hwy::TargetName(target));
    for (const Case& c : cases) {
      SCOPED_TRACE(c.equation);
      EvalStats stats;
      const expr::Tape field = expr::compile(c.equation, SourceLoc{"test", 1, 1});
      const LinePencil pencil(field, glm::dvec3(-1), glm::dvec3(1), 1, c.kind, c.at, stats);
      ASSERT_TRUE(pencil.valid());
      for (int trial = 0; trial < 40; ++trial) {
        const int count = 1 + trial % PolynomialSource::max_restrict_many;
        RayQuery queries[PolynomialSource::max_restrict_many];
        for (int i = 0; i < count; ++i) {
          RayQuery& q = queries[i];
          q.field = &field;
          q.origin = glm::dvec3(inside(rng), inside(rng), inside(rng)) * 0.6;
          q.direction = c.kind == LinePencil::Kind::point ? glm::normalize(c.at - q.origin) : -c.at;
          q.t0 = 0.3 * unit(rng);
          q.t1 = q.t0 + 2 * unit(rng);
          const double u = unit(rng);
          if (u < 0.1) q.direction = glm::normalize(q.direction + glm::dvec3(1e-5, 0, 0));  // off it
          else if (u < 0.15) q.t1 = q.t0;                                                 // empty
          else if (u < 0.2) q.origin *= 40;                           // past the rectangle, mostly
        }
        const PolynomialSource* sources[PolynomialSource::max_restrict_many];
        const RayQuery* pointers[PolynomialSource::max_restrict_many];
        RayPolynomial many[PolynomialSource::max_restrict_many];
        RayPolynomial* out[PolynomialSource::max_restrict_many];
        bool ok[PolynomialSource::max_restrict_many];
        for (int i = 0; i < count; ++i) sources[i] = &pencil, pointers[i] = &queries[i], out[i] = &many[i];
        pencil.restrict_many(sources, pointers, count, out, ok);
        for (int i = 0; i < count; ++i) {
          RayPolynomial one;
          ASSERT_EQ(ok[i], pencil.restrict(queries[i], one)) << "trial " << trial << " lane " << i;
          if (!ok[i]) {
            ++refused;
            continue;
          }
          ++served;
          EXPECT_EQ(many[i].degree, one.degree);
          EXPECT_EQ(many[i].t0, one.t0);
          EXPECT_EQ(many[i].span, one.span);
          for (int k = 0; k <= RayPolynomial::max_degree; ++k)
            ASSERT_EQ(std::bit_cast<uint64_t>(many[i].c[static_cast<size_t>(k)]),
                      std::bit_cast<uint64_t>(one.c[static_cast<size_t>(k)]))
                << "trial " << trial << " lane " << i << " k " << k;
        }
      }
    }
  }
  hwy::SetSupportedTargetsForTest(0);
  // Both kinds of answer were asked for.
  EXPECT_GT(served, 1000);
  EXPECT_GT(refused, 100);
}

TEST(Pencil, LinesLocatedInLanesHaveTheOneAtATimeBits) {
  // locate_many (roots/pencil_sum's pencil_locate, a query a lane) against locate for each
  // query alone: the same verdict, and for the lines served the same tile and the same bits of
  // û, v̂, shift and span. The queries: through the light (or along the direction), turned off
  // it by a sine just under and just over line_tolerance (1e-9) and by far more, from behind a
  // point light, crossing Π past the fitted rectangle or in its margin, with an empty or a NaN
  // span; counts 1 … 8 (not all multiples of a vector's 2, 4 or 8 lanes); pencils of one fit
  // and of 2×2 and 3×3 tiles, of a ball and of a box, of both kinds, on every Highway target.
  struct Case {
    const char* equation;
    double sphere_radius;  // 0: the box [−1, 1]³
    LinePencil::Kind kind;
    glm::dvec3 at;
  };
  const Case cases[] = {
      {"x^2 + y^2 + z^2 - 1.2", 1, LinePencil::Kind::point, {0.3, 0.2, 6}},
      {"x^2 + y^2 + z^2 - 1.2", 1, LinePencil::Kind::point, {0, 0, 1.05}},  // 3×3 tiles
      {"x^2 + y^2 + z^2 - 1.2", 0, LinePencil::Kind::point, {4, -3, 5}},    // a box
      {surfaces[5].equation, 1, LinePencil::Kind::point, {0, 0, 1.6}},      // 2×2 tiles
      {surfaces[2].equation, 1, LinePencil::Kind::direction,
       glm::normalize(glm::dvec3(1, -2, 0.5))},
      {surfaces[2].equation, 0, LinePencil::Kind::direction, glm::dvec3(0, 0, -3)},
  };
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> inside(-1, 1), unit(0, 1);
  int served = 0, refused = 0, served_under = 0, refused_over = 0;
  for (int64_t target : testing_support::hwy_targets()) {
    hwy::SetSupportedTargetsForTest(target);
    SCOPED_TRACE(hwy::TargetName(target));
    for (const Case& c : cases) {
      SCOPED_TRACE(c.equation);
      EvalStats stats;
      const expr::Tape field = expr::compile(c.equation, SourceLoc{"test", 1, 1});
      const LinePencil pencil(field, glm::dvec3(-1), glm::dvec3(1), c.sphere_radius, c.kind, c.at,
                              stats);
      ASSERT_TRUE(pencil.valid());
      const bool point = c.kind == LinePencil::Kind::point;
      std::vector<bool> tile_seen(static_cast<size_t>(pencil.tiles() * pencil.tiles()));
      for (int trial = 0; trial < 200; ++trial) {
        const int count = 1 + trial % PolynomialSource::max_restrict_many;
        RayQuery queries[PolynomialSource::max_restrict_many];
        enum class Turn { none, under, over } turned[PolynomialSource::max_restrict_many] = {};
        for (int i = 0; i < count; ++i) {
          RayQuery& q = queries[i];
          q.field = &field;
          // Within the bounds' ball and a little past it: lines crossing Π in the outer tiles'
          // margins, and some past them.
          q.origin = glm::dvec3(inside(rng), inside(rng), inside(rng)) * 1.1;
          q.direction = point ? c.at - q.origin : -c.at;
          if (unit(rng) < 0.5) q.direction = glm::normalize(q.direction);
          q.t0 = 0.3 * unit(rng);
          q.t1 = q.t0 + 2 * unit(rng);
          // A unit vector perpendicular to the direction, to turn it off its line by a sine s.
          const glm::dvec3 across =
              glm::normalize(glm::cross(q.direction, glm::dvec3(0.3, -0.7, 0.2)));
          const auto turn = [&](double s) {
            q.direction += (s * glm::length(q.direction)) * across;
          };
          const double u = unit(rng);
          if (u < 0.08) turn(0.9e-9), turned[i] = Turn::under;
          else if (u < 0.16) turn(1.1e-9), turned[i] = Turn::over;
          else if (u < 0.2) turn(1e-5);
          else if (u < 0.25) q.t1 = q.t0;  // empty
          else if (u < 0.27) q.t1 = std::numeric_limits<double>::quiet_NaN();
          else if (u < 0.32) q.origin *= 40;  // past the rectangle, mostly
          else if (u < 0.36 && point) {
            // Behind the light, on a line through it: h ≤ 0.
            q.origin = c.at + (0.5 + unit(rng)) * (c.at - q.origin);
            q.direction = c.at - q.origin;
          }
        }
        const RayQuery* pointers[PolynomialSource::max_restrict_many];
        for (int i = 0; i < count; ++i) pointers[i] = &queries[i];
        PencilLocated many;
        pencil.locate_many(pointers, count, many);
        EXPECT_EQ(many.ok >> count, 0u) << "trial " << trial;
        for (int i = 0; i < count; ++i) {
          LinePencil::Line one;
          const bool ok = pencil.locate(queries[i], one);
          ASSERT_EQ(((many.ok >> i) & 1u) != 0, ok) << "trial " << trial << " lane " << i;
          if (!ok) {
            ++refused;
            refused_over += turned[i] == Turn::over;
            continue;
          }
          ++served;
          served_under += turned[i] == Turn::under;
          tile_seen[static_cast<size_t>(one.tile)] = true;
          EXPECT_EQ(many.tile[i], one.tile) << "trial " << trial << " lane " << i;
          EXPECT_EQ(std::bit_cast<uint64_t>(many.uh[i]), std::bit_cast<uint64_t>(one.uh));
          EXPECT_EQ(std::bit_cast<uint64_t>(many.vh[i]), std::bit_cast<uint64_t>(one.vh));
          EXPECT_EQ(std::bit_cast<uint64_t>(many.shift[i]), std::bit_cast<uint64_t>(one.shift));
          EXPECT_EQ(std::bit_cast<uint64_t>(many.span[i]), std::bit_cast<uint64_t>(one.span));
        }
      }
      // Every tile took some of the lines.
      EXPECT_EQ(std::count(tile_seen.begin(), tile_seen.end(), true),
                static_cast<long>(tile_seen.size()));
    }
  }
  hwy::SetSupportedTargetsForTest(0);
  // Both answers were asked for, and the turns on either side of the tolerance fell on either
  // side of it.
  EXPECT_GT(served, 2000);
  EXPECT_GT(refused, 1000);
  EXPECT_GT(served_under, 200);
  EXPECT_GT(refused_over, 200);
}

TEST(Pencil, RefusesWhatItCannotServe) {
  EvalStats s;
  const expr::Tape sphere = expr::compile("x^2 + y^2 + z^2 - 1", SourceLoc{"test", 1, 1});
  const glm::dvec3 lo(-1), hi(1);
  // Not a polynomial.
  const expr::Tape sdf = expr::compile("sqrt(x^2 + y^2 + z^2) - 1", SourceLoc{"test", 1, 1});
  EXPECT_FALSE(LinePencil(sdf, lo, hi, 0, LinePencil::Kind::point, glm::dvec3(5), s).valid());
  // A point light inside the bounds (or on them), or so close that they project wider than
  // max_tiles_per_side tiles can cover.
  const expr::Tape octic = expr::compile("(x^2 + y^2 + z^2)^4 - 1", SourceLoc{"test", 1, 1});
  EXPECT_FALSE(LinePencil(sphere, lo, hi, 0, LinePencil::Kind::point, glm::dvec3(0.5, 0, 0), s).valid());
  EXPECT_FALSE(LinePencil(sphere, lo, hi, 1, LinePencil::Kind::point, glm::dvec3(0, 0, 0.99), s).valid());
  EXPECT_FALSE(LinePencil(sphere, lo, hi, 1, LinePencil::Kind::point, glm::dvec3(0, 0, 1), s).valid());
  EXPECT_FALSE(LinePencil(octic, lo, hi, 1, LinePencil::Kind::point, glm::dvec3(0, 0, 1.05), s).valid());
  // The box [−1, 1]³ (radius √3) from 1.2: too wide for one fit, and inside the ball through
  // its corners, where no tiles are fitted.
  EXPECT_FALSE(LinePencil(sphere, lo, hi, 0, LinePencil::Kind::point, glm::dvec3(0, 0, 1.2), s).valid());
  // The same light serves a quadric with one fit, an octic — whose rounding grows like spread⁸ —
  // with 2×2 tiles (spread 1.28: 1.28⁸ > 4, 0.64 ≤ 0.65·4^⅛); a quadric at 1.05 with 3×3.
  const LinePencil quadric(sphere, lo, hi, 1, LinePencil::Kind::point, glm::dvec3(0, 0, 1.6), s);
  EXPECT_TRUE(quadric.valid());
  EXPECT_EQ(quadric.tiles(), 1);
  const LinePencil tiled(octic, lo, hi, 1, LinePencil::Kind::point, glm::dvec3(0, 0, 1.6), s);
  EXPECT_TRUE(tiled.valid());
  EXPECT_EQ(tiled.tiles(), 2);
  EXPECT_EQ(LinePencil(sphere, lo, hi, 1, LinePencil::Kind::point, glm::dvec3(0, 0, 1.05), s).tiles(), 3);
  EXPECT_TRUE(LinePencil(sphere, lo, hi, 0, LinePencil::Kind::point, glm::dvec3(0, 0, 6), s).valid());
  EXPECT_EQ(LinePencil::tiles_per_side(0, 8), 0);
  EXPECT_EQ(LinePencil::tiles_per_side(1.6, 7), 3);  // Labs' septic under vs_povray's light
  // Degenerate bounds, or no direction.
  EXPECT_FALSE(LinePencil(sphere, glm::dvec3(0), glm::dvec3(0), 0, LinePencil::Kind::direction,
                          glm::dvec3(0, 0, 1), s).valid());
  EXPECT_FALSE(LinePencil(sphere, lo, hi, 0, LinePencil::Kind::direction, glm::dvec3(0), s).valid());

  // A ray off the pencil (not toward the light) is handed back to the Jet evaluation.
  const LinePencil point(sphere, lo, hi, 0, LinePencil::Kind::point, glm::dvec3(0, 0, 6), s);
  ASSERT_TRUE(point.valid());
  RayQuery q;
  q.field = &sphere;
  q.origin = glm::dvec3(0.2, 0.1, -0.3);
  q.direction = glm::normalize(glm::dvec3(0, 0, 6) - q.origin);
  q.t1 = 1;
  RayPolynomial p;
  EXPECT_TRUE(point.restrict(q, p));
  q.direction = glm::normalize(q.direction + glm::dvec3(1e-6, 0, 0));
  EXPECT_FALSE(point.restrict(q, p));
  q.direction = -q.direction;  // away from the light, but on the line through it
  q.direction = glm::normalize(q.origin - glm::dvec3(0, 0, 6));
  EXPECT_TRUE(point.restrict(q, p));
  const LinePencil along(sphere, lo, hi, 0, LinePencil::Kind::direction, glm::dvec3(0, 1, 0), s);
  ASSERT_TRUE(along.valid());
  q.direction = glm::dvec3(0, 1, 0);
  EXPECT_TRUE(along.restrict(q, p));
  q.direction = glm::normalize(glm::dvec3(1e-6, 1, 0));
  EXPECT_FALSE(along.restrict(q, p));
  q.t1 = 0;  // an empty span
  q.direction = glm::dvec3(0, 1, 0);
  EXPECT_FALSE(along.restrict(q, p));
}

}  // namespace
}  // namespace zs
