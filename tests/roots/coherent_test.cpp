// The coherent restriction (roots/coherent) against the per-ray Jet restriction it replaces:
// the same polynomial coefficients to 1e-12 of their magnitude on every ray of a camera-like
// family, and the same first roots from the Sturm strategy; a row's rays in vector lanes to the
// bits of one at a time.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "roots/coherent.h"
#include "roots/polynomial.h"
#include "hwy/targets.h"
#include "../support/hwy_targets.h"

namespace zs {
namespace {

/// A pinhole camera at (3.2, 2.6, 4.3) looking at the origin, 40° vertical field of view,
/// W = H = 512: direction(px, py) = f0 − w + px·fu + py·fv.
AffineRays pinhole(double size) {
  const glm::dvec3 eye(3.2, 2.6, 4.3);
  const glm::dvec3 w = glm::normalize(eye);
  const glm::dvec3 u = glm::normalize(glm::cross(glm::dvec3(0, 1, 0), w));
  const glm::dvec3 v = glm::cross(w, u);
  const double h = std::tan(20 * M_PI / 180);
  AffineRays r;
  r.o0 = eye;
  r.d0 = -h * u + h * v - w;
  r.du = (2 * h / size) * u;
  r.dv = (-2 * h / size) * v;
  return r;
}

struct Surface {
  const char* name;
  const char* equation;
};

const Surface surfaces[] = {
    {"sphere", "x^2 + y^2 + z^2 - 1.2"},
    {"kummer", "(x^2 + y^2 + z^2 - 1.69)^2 - 3.0710659898477157*(1 - z - sqrt(2)*x)*(1 - z + sqrt(2)*x)*(1 + z + sqrt(2)*y)*(1 + z - sqrt(2)*y)"},
    {"barth6", "4*(2.618*x^2 - y^2)*(2.618*y^2 - z^2)*(2.618*z^2 - x^2) - 4.236*(x^2 + y^2 + z^2 - 1)^2"},
    {"chmutov8", "(128*x^8 - 256*x^6 + 160*x^4 - 32*x^2 + 1) + (128*y^8 - 256*y^6 + 160*y^4 - 32*y^2 + 1) + (128*z^8 - 256*z^6 + 160*z^4 - 32*z^2 + 1) + 1"},
    {"dodecic", "(x^2 + y^2 + z^2)^6 - 3*x^4*y^4*z^4 + x*y*z - 1"},
};

class Coherent : public ::testing::TestWithParam<Surface> {};

/// The restriction of f to the pinhole's rays over the whole image, expanded about τc where the
/// central ray passes nearest the origin.
CoherentRestriction image_restriction(const expr::Tape& f, const AffineRays& rays, double size,
                                      EvalStats& build) {
  const glm::dvec3 c = rays.direction(size / 2, size / 2);
  const double tau_c = glm::dot(-rays.o0, c) / glm::dot(c, c);
  return CoherentRestriction(f, rays, 0, size, 0, size, tau_c, build);
}

TEST_P(Coherent, SameCoefficientsAndRootsAsTheJetRestriction) {
  const double size = 512, radius = 1.8;
  const expr::Tape f = expr::compile(GetParam().equation, SourceLoc{"test", 1, 1});
  const AffineRays rays = pinhole(size);
  EvalStats build;
  const CoherentRestriction coherent = image_restriction(f, rays, size, build);
  ASSERT_TRUE(coherent.valid());
  EXPECT_EQ(build.evals, static_cast<uint64_t>((f.degree() + 1) * (f.degree() + 1)));

  const SturmFinder sturm(PolynomialOptions{1e-10, 60});
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> pixel(0, size);
  CoherentRestriction::Row row;
  int rays_in = 0, hits = 0;
  double worst = 0;
  for (int n = 0; n < 3000; ++n) {
    const double px = pixel(random), py = pixel(random);
    const glm::dvec3 d = rays.direction(px, py);
    const double length = glm::length(d);
    const glm::dvec3 unit = d / length;
    // Clip the unit-speed ray o + t·unit to the sphere of `radius`, as ImplicitObject does.
    const double b = glm::dot(rays.o0, unit), cc = glm::dot(rays.o0, rays.o0) - radius * radius;
    const double disc = b * b - cc;
    if (disc <= 0) continue;
    const double t_in = -b - std::sqrt(disc), t_out = -b + std::sqrt(disc);
    ++rays_in;
    RayQuery q;
    q.field = &f;
    q.origin = rays.o0 + t_in * unit;
    q.direction = unit;
    q.t0 = 0;
    q.t1 = t_out - t_in;
    q.t_offset = t_in;
    EvalStats s;
    const auto jet = restrict_to_ray(q, s);
    ASSERT_TRUE(jet);
    coherent.row(py, row);
    RayPolynomial p;
    ASSERT_TRUE(coherent.restrict(row, px, t_in / length, q.t1 / length, q.t1, p));
    double magnitude = 0;
    for (int k = 0; k <= f.degree(); ++k) magnitude += std::abs(jet->c[static_cast<size_t>(k)]);
    for (int k = 0; k <= f.degree(); ++k) {
      const double e = std::abs(p.c[static_cast<size_t>(k)] - jet->c[static_cast<size_t>(k)]) / magnitude;
      worst = std::max(worst, e);
      EXPECT_LE(e, 1e-12) << GetParam().name << " pixel (" << px << ", " << py << ") k=" << k;
    }
    EXPECT_EQ(p.span, jet->span);
    // The same first root through the strategy, with the polynomial handed over.
    RayQuery handed = q;
    handed.polynomial = &p;
    EvalStats s1, s2;
    const auto expected = sturm.first_root(q, s1);
    const auto got = sturm.first_root(handed, s2);
    EXPECT_EQ(s2.evals, 0u);
    EXPECT_EQ(s2.coherent, 1u);
    ASSERT_EQ(expected.has_value(), got.has_value()) << GetParam().name << " pixel (" << px << ", " << py << ")";
    if (expected) {
      ++hits;
      EXPECT_NEAR(got->t, expected->t, 1e-8 * q.t1);
    }
  }
  EXPECT_GT(rays_in, 500);
  EXPECT_GT(hits, 100);
  RecordProperty("worst_relative_coefficient_error", std::to_string(worst));
}

TEST_P(Coherent, ARowsRaysInLanesHaveTheOneAtATimeBits) {
  // restrict_many (a row's pixels in vector lanes, roots/pencil_sum's row_lines) against
  // restrict for each pixel alone: the same answers, and the same bits of every coefficient,
  // degree and span, for batches of 1 … 8 pixels, on every Highway target this CPU runs.
  const double size = 512;
  const expr::Tape f = expr::compile(GetParam().equation, SourceLoc{"test", 1, 1});
  const AffineRays rays = pinhole(size);
  EvalStats build;
  const CoherentRestriction coherent = image_restriction(f, rays, size, build);
  ASSERT_TRUE(coherent.valid());
  std::mt19937_64 random(23);
  std::uniform_real_distribution<double> pixel(0, size), unit(0, 1);
  CoherentRestriction::Row row;
  int compared = 0, trimmed = 0;
  for (int64_t target : testing_support::hwy_targets()) {
    hwy::SetSupportedTargetsForTest(target);
    SCOPED_TRACE(hwy::TargetName(target));
    for (int trial = 0; trial < 200; ++trial) {
      const int count = 1 + trial % 8;
      coherent.row(pixel(random), row);
      double u[8], tau0[8], tau_span[8], t_span[8];
      RayPolynomial many[8];
      RayPolynomial* out[8];
      bool ok[8];
      for (int l = 0; l < count; ++l) {
        u[l] = pixel(random);
        const double length = glm::length(rays.direction(u[l], row.v));
        t_span[l] = 4 * unit(random);
        tau0[l] = (4 + 3 * unit(random)) / length;
        tau_span[l] = t_span[l] / length;
        out[l] = &many[l];
      }
      coherent.restrict_many(row, count, u, tau0, tau_span, t_span, out, ok);
      for (int l = 0; l < count; ++l) {
        RayPolynomial one;
        ASSERT_EQ(ok[l], coherent.restrict(row, u[l], tau0[l], tau_span[l], t_span[l], one));
        if (!ok[l]) continue;
        ++compared;
        trimmed += one.degree < f.degree();
        EXPECT_EQ(many[l].degree, one.degree);
        EXPECT_EQ(many[l].t0, one.t0);
        EXPECT_EQ(many[l].span, one.span);
        for (int k = 0; k <= RayPolynomial::max_degree; ++k)
          ASSERT_EQ(std::bit_cast<uint64_t>(many[l].c[static_cast<size_t>(k)]),
                    std::bit_cast<uint64_t>(one.c[static_cast<size_t>(k)]))
              << "trial " << trial << " lane " << l << " k " << k;
      }
    }
  }
  hwy::SetSupportedTargetsForTest(0);
  EXPECT_GT(compared, 500);
  RecordProperty("trimmed", std::to_string(trimmed));
}

INSTANTIATE_TEST_SUITE_P(Surfaces, Coherent, ::testing::ValuesIn(surfaces),
                         [](const auto& test) { return std::string(test.param.name); });

TEST(Coherent, RejectsWhatItCannotServe) {
  EvalStats s;
  const AffineRays rays = pinhole(64);
  const expr::Tape sdf = expr::compile("sqrt(x^2 + y^2 + z^2) - 1", SourceLoc{"test", 1, 1});
  EXPECT_FALSE(CoherentRestriction(sdf, rays, 0, 64, 0, 64, 5, s).valid());
  const expr::Tape sphere = expr::compile("x^2 + y^2 + z^2 - 1", SourceLoc{"test", 1, 1});
  EXPECT_FALSE(CoherentRestriction(sphere, rays, 0, 0, 0, 64, 5, s).valid());  // empty u range
}

TEST(Coherent, ShiftedRestrictionIsShiftAndScaleThenTrimToTheBit) {
  // The registers-only shift, scaling and trimming of the pixel and pencil sums against the two
  // steps on a RayPolynomial, for every degree, with leading terms at, just above and just below
  // the trimming threshold (64 ε/2 of Σ|c_k| after the shift), and shifts both ways.
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> unit(-1, 1);
  int trimmed = 0, kept = 0;
  for (int n = 1; n <= RayPolynomial::max_degree; ++n)
    for (int trial = 0; trial < 400; ++trial) {
      double c[RayPolynomial::max_degree + 1];
      for (int k = 0; k <= n; ++k) c[k] = unit(rng) * std::pow(10.0, 3 * unit(rng));
      const double shift = trial % 3 == 0 ? 0.0 : unit(rng), span = std::pow(2.0, 2 * unit(rng));
      // Leading terms tiny after the shift: with no shift they stay what they are.
      // Or a tiny term below a leading one that is not: nothing is trimmed.
      if (trial % 3 == 0) {
        double total = 0;
        for (int k = 0; k <= n; ++k) total += std::abs(c[k] * std::pow(span, k));
        const double threshold = 32 * std::numeric_limits<double>::epsilon() * total;
        if (trial % 2 == 0) {
          const int tiny = 1 + trial % std::max(1, n);
          for (int k = n; k > n - tiny && k > 0; --k)
            c[k] = (trial % 4 == 0 ? 0.5 : 2.0) * threshold / std::pow(span, k);
        } else if (n >= 2) {
          c[n - 1] = 0.25 * threshold / std::pow(span, n - 1);
        }
      }
      RayPolynomial want;
      std::copy(c, c + n + 1, want.c.begin());
      std::fill(want.c.begin() + n + 1, want.c.end(), 7.0);  // trim_restriction zeroes them
      ASSERT_TRUE(shift_and_scale(want.c.data(), n, shift, span));
      trim_restriction(want, n);
      RayPolynomial got;
      std::fill(got.c.begin(), got.c.end(), 7.0);
      ASSERT_TRUE(shifted_restriction(c, n, shift, span, got));
      ASSERT_EQ(got.degree, want.degree) << n << " " << trial;
      for (int k = 0; k <= RayPolynomial::max_degree; ++k)
        ASSERT_EQ(got.c[static_cast<size_t>(k)], want.c[static_cast<size_t>(k)]) << n << " " << trial << " " << k;
      (got.degree < n ? trimmed : kept) += 1;
    }
  EXPECT_GT(trimmed, 300);
  EXPECT_GT(kept, 3000);
  // A coefficient that is not finite: false.
  double c[3] = {1, std::numeric_limits<double>::infinity(), 1};
  RayPolynomial p;
  EXPECT_FALSE(shifted_restriction(c, 2, 0.5, 1, p));
}

}  // namespace
}  // namespace zs
