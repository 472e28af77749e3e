// The sturm strategy's hinted first root for eight rays at once (roots/polynomial_wide) against
// hinted_first_root lane by lane: the same bracket to the bit and the same counts, or the same
// verdict that the hint proves nothing — on polynomials of every degree built from known roots,
// with hints near, past and far from the first root, on every Highway target; and against the
// closed-form roots of the polynomials themselves.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "../support/hwy_targets.h"
#include "../support/random.h"
#include "hwy/targets.h"

#include "roots/exclusion.h"
#include "roots/polynomial.h"
#include "roots/polynomial_wide.h"

namespace zs {
namespace {

using testing_support::Random;

/// scale·Π(s − r_i) over `roots`, times (s² + q) for each q in `complex` (no real roots there).
RayPolynomial from_roots(const std::vector<double>& roots, const std::vector<double>& complex,
                         double scale) {
  RayPolynomial p;
  p.c[0] = scale;
  int n = 0;
  auto multiply = [&](double c0, double c1, double c2) {  // by c0 + c1·s + c2·s²
    std::array<double, RayPolynomial::max_degree + 1> r{};
    for (int k = 0; k <= n; ++k) {
      r[static_cast<size_t>(k)] += c0 * p.c[static_cast<size_t>(k)];
      r[static_cast<size_t>(k + 1)] += c1 * p.c[static_cast<size_t>(k)];
      if (c2 != 0) r[static_cast<size_t>(k + 2)] += c2 * p.c[static_cast<size_t>(k)];
    }
    p.c = r;
    n += c2 != 0 ? 2 : 1;
  };
  for (double r : roots) multiply(-r, 1, 0);
  for (double q : complex) multiply(q, 0, 1);
  p.degree = n;
  p.t0 = 0.25;
  p.span = 3;
  return p;
}

/// A random polynomial of `degree` whose first root in (0, 1) is `first` (or none when first ≥ 1),
/// with the other real roots past it or outside [0, 1], and complex pairs to fill the degree.
RayPolynomial random_polynomial(Random& rng, int degree, double first) {
  std::vector<double> roots, complex;
  if (first < 1) roots.push_back(first);
  while (static_cast<int>(roots.size() + 2 * complex.size()) < degree) {
    const int left = degree - static_cast<int>(roots.size() + 2 * complex.size());
    const double kind = rng.uniform();
    if (left >= 2 && kind < 0.4) {
      complex.push_back(rng.uniform(0.01, 2));
    } else if (kind < 0.7) {
      roots.push_back(first + rng.uniform(0.001, 1.5));  // past the first
    } else {
      roots.push_back(rng.uniform(-2, -0.01));  // behind the ray
    }
  }
  return from_roots(roots, complex, (rng.uniform() < 0.5 ? -1 : 1) * std::pow(10.0, rng.uniform(-6, 6)));
}

struct Reference {
  std::optional<Root> root;
  EvalStats stats;
};

/// Eight lanes of one degree: some hinted near their first root, some a little off, some
/// without a hint or past the root, two roots within reach, a root exactly on a sample.
void check_batch(Random& rng, int degree, int count, int& certified, int& uncertified) {
  RayPolynomial polys[PolynomialLanes::lanes];
  PolynomialLanes lanes{};
  lanes.degree = degree;
  for (int i = 0; i < count; ++i) {
    const double first = rng.uniform() < 0.1 ? 1.5 : rng.uniform(0.002, 0.998);
    RayPolynomial& p = polys[i];
    p = random_polynomial(rng, degree, first);
    const double kind = rng.uniform();
    if (kind < 0.5) p.hint = first + rng.uniform(-1, 1) * hint_half_width;  // near: the usual case
    else if (kind < 0.7) p.hint = first + rng.uniform(-1, 1) * hint_reach;  // off by a pixel or so
    else if (kind < 0.8) p.hint = std::numeric_limits<double>::quiet_NaN();
    else if (kind < 0.9) p.hint = rng.uniform(-0.5, 1.5);  // anywhere, out of range too
    else p.hint = first + hint_half_width;  // the left sample, h − w, on the root itself
    if (!(p.hint > 0 && p.hint < 1) && rng.uniform() < 0.5) p.hint = 0.5;
    if (p.c[0] == 0) continue;
    for (int k = 0; k <= degree; ++k) lanes.c[k][i] = p.c[static_cast<size_t>(k)];
    lanes.hint[i] = p.hint;
    lanes.tolerance[i] = rng.uniform() < 0.5 ? 1e-9 : 1e-13;
    lanes.active |= 1u << i;
  }
  HintedLanes got;
  hinted_first_roots(lanes, got);
  for (int i = 0; i < count; ++i) {
    if (!((lanes.active >> i) & 1u)) continue;
    const std::string what = "degree " + std::to_string(degree) + " lane " + std::to_string(i) +
                             " hint " + std::to_string(polys[i].hint);
    Reference want;
    want.root = hinted_first_root(polys[i], lanes.tolerance[i], want.stats);
    ASSERT_NE(got.outcome[i], HintedOutcome::scalar) << what;  // finite, within budget here
    ASSERT_EQ(got.outcome[i] == HintedOutcome::root, want.root.has_value()) << what;
    if (!want.root) {
      ++uncertified;
      EXPECT_EQ(want.stats.brackets, 0u) << what;
      continue;
    }
    ++certified;
    const Root root = polys[i].root_of(got.bracket[i]);
    EXPECT_EQ(root.t, want.root->t) << what;  // to the bit
    EXPECT_EQ(root.t_err, want.root->t_err) << what;
    EXPECT_EQ(static_cast<uint64_t>(got.refine_iterations[i]), want.stats.refine_iterations) << what;
    EXPECT_EQ(want.stats.brackets, 1u) << what;
  }
}

TEST(PolynomialWide, EveryLaneIsHintedFirstRootsToTheBit) {
  const auto targets = testing_support::hwy_targets();
  EXPECT_GE(targets.size(), 2u);
  for (int64_t target : targets) {
    hwy::SetSupportedTargetsForTest(target);
    SCOPED_TRACE(hwy::TargetName(target));
    Random rng(20261224);
    int certified = 0, uncertified = 0;
    for (int degree = 1; degree <= RayPolynomial::max_degree; ++degree)
      for (int batch = 0; batch < 60; ++batch)
        check_batch(rng, degree, 1 + batch % PolynomialLanes::lanes, certified, uncertified);
    // Both verdicts are exercised, and the hint settles most rays it is near.
    EXPECT_GT(certified, 2000);
    EXPECT_GT(uncertified, 1000);
  }
  hwy::SetSupportedTargetsForTest(0);
}

TEST(PolynomialWide, TheRootIsTheFirstRootOfThePolynomial) {
  // Independent of hinted_first_root: the bracket holds the smallest root in (0, 1) of a
  // polynomial built from its roots, to the tolerance asked for.
  Random rng(7);
  int checked = 0;
  for (int degree : {2, 4, 6, 8, 12, 16})
    for (int batch = 0; batch < 40; ++batch) {
      PolynomialLanes lanes{};
      lanes.degree = degree;
      double first[PolynomialLanes::lanes];
      for (int i = 0; i < PolynomialLanes::lanes; ++i) {
        first[i] = rng.uniform(0.05, 0.95);
        std::vector<double> roots{first[i]}, complex;
        while (static_cast<int>(roots.size() + 2 * complex.size()) + 2 <= degree)
          complex.push_back(rng.uniform(0.5, 2));
        if (static_cast<int>(roots.size() + 2 * complex.size()) < degree) roots.push_back(-0.5);
        const RayPolynomial p = from_roots(roots, complex, 1);
        for (int k = 0; k <= degree; ++k) lanes.c[k][i] = p.c[static_cast<size_t>(k)];
        lanes.hint[i] = first[i] + rng.uniform(-1, 1) * hint_half_width;
        lanes.tolerance[i] = 1e-12;
        lanes.active |= 1u << i;
      }
      HintedLanes got;
      hinted_first_roots(lanes, got);
      for (int i = 0; i < PolynomialLanes::lanes; ++i) {
        ASSERT_EQ(got.outcome[i], HintedOutcome::root) << degree << " " << i;
        const Bracket<double>& br = got.bracket[i];
        EXPECT_LE(br.a, first[i] + 1e-12) << degree;
        EXPECT_GE(br.b, first[i] - 1e-12) << degree;
        EXPECT_LE(br.b - br.a, 1e-12) << degree;
        ++checked;
      }
    }
  EXPECT_EQ(checked, 6 * 40 * PolynomialLanes::lanes);
}

/// A polynomial of `degree` whose real roots in (0, 1), if any, come in a pair `gap` apart, or
/// whose complex pair nearest the ray passes `depth` off the real axis (a near miss): the rays
/// the certificates on [0, 1] leave to the isolation.
RayPolynomial near_pair(Random& rng, int degree, int* inside = nullptr) {
  std::vector<double> roots, complex;
  const double at = rng.uniform(0.05, 0.9);
  if (degree >= 2 && rng.uniform() < 0.5) {
    roots = {at, at + rng.uniform(0.02, 0.3)};
    if (inside) *inside = 1 + (roots[1] < 1);
  } else if (degree >= 2) {
    // (s − at)² + depth², shifted: complex roots at ± i·depth about `at`.
    const double depth = std::pow(10.0, rng.uniform(-3, -0.5));
    std::vector<double> far;
    for (int left = degree - 2; left > 0; left = degree - 2 - static_cast<int>(far.size() + 2 * complex.size())) {
      if (left >= 2 && rng.uniform() < 0.5) complex.push_back(rng.uniform(0.05, 2));
      else far.push_back(rng.uniform(-2, -0.01));
    }
    RayPolynomial q = from_roots(far, complex, rng.uniform() < 0.5 ? -1 : 1);
    // times s² − 2·at·s + at² + depth²
    std::array<double, RayPolynomial::max_degree + 1> r{};
    for (int k = 0; k <= q.degree; ++k) {
      const double c = q.c[static_cast<size_t>(k)];
      r[static_cast<size_t>(k)] += (at * at + depth * depth) * c;
      r[static_cast<size_t>(k + 1)] += -2 * at * c;
      r[static_cast<size_t>(k + 2)] += c;
    }
    q.c = r;
    q.degree += 2;
    if (inside) *inside = 0;
    return q;
  }
  if (inside && roots.empty()) *inside = 0;
  while (static_cast<int>(roots.size() + 2 * complex.size()) < degree) {
    if (degree - static_cast<int>(roots.size() + 2 * complex.size()) >= 2 && rng.uniform() < 0.5)
      complex.push_back(rng.uniform(0.05, 2));
    else
      roots.push_back(rng.uniform() < 0.5 ? rng.uniform(-2, -0.01) : rng.uniform(1.01, 3));
  }
  return from_roots(roots, complex, (rng.uniform() < 0.5 ? -1 : 1) * std::pow(10.0, rng.uniform(-3, 3)));
}

TEST(PolynomialWide, ShadowLanesTakeAnyRootsCertificatesAndIsolation) {
  // Each lane's verdict is the scalar steps' (certain_variations of the Bernstein form, then
  // certain_sign_change, then interior_sign_change, then the isolation to lane_isolation_depth,
  // sturm's), and agrees with the roots the polynomial was built from: none means no root in
  // [0, 1]; a root by the ends' signs an odd number of them in (0, 1), by an interior sign
  // change or the isolation at least one.
  const auto targets = testing_support::hwy_targets();
  for (int64_t target : targets) {
    hwy::SetSupportedTargetsForTest(target);
    SCOPED_TRACE(hwy::TargetName(target));
    Random rng(99);
    int none = 0, root = 0, undecided = 0, isolated_nones = 0, isolated_roots = 0, interior_roots = 0;
    for (int degree = 1; degree <= RayPolynomial::max_degree; ++degree)
      for (int batch = 0; batch < 40; ++batch) {
        PolynomialLanes lanes{};
        lanes.degree = degree;
        RayPolynomial polys[PolynomialLanes::lanes];
        int inside[PolynomialLanes::lanes] = {};
        for (int i = 0; i < PolynomialLanes::lanes; ++i) {
          // Roots anywhere in [−1, 2]: none, one or several in (0, 1).
          std::vector<double> roots, complex;
          while (static_cast<int>(roots.size() + 2 * complex.size()) < degree) {
            if (degree - static_cast<int>(roots.size() + 2 * complex.size()) >= 2 && rng.uniform() < 0.5)
              complex.push_back(rng.uniform(0.01, 1));
            else
              roots.push_back(rng.uniform(-1, 2));
          }
          for (double r : roots) inside[i] += r > 0 && r < 1;
          polys[i] = from_roots(roots, complex, rng.uniform() < 0.5 ? -2.5 : 0.75);
          if (i % 4 == 3) polys[i] = near_pair(rng, degree, &inside[i]);  // near misses, pairs
          for (int k = 0; k <= degree; ++k) lanes.c[k][i] = polys[i].c[static_cast<size_t>(k)];
          lanes.active |= 1u << i;
        }
        AnyLanes got;
        certain_any_roots(lanes, got);
        for (int i = 0; i < PolynomialLanes::lanes; ++i) {
          const RayPolynomial& p = polys[i];
          const BernsteinForm form = bernstein_form(p);
          const int variations = certain_variations(form);
          const double end = p(1.0);
          const bool certain_root = variations != 0 && end != 0 && certain_sign_change(p);
          // The interior samples, then what solve's isolation decides within the levels the
          // lanes build.
          const bool sampled = variations != 0 && !certain_root;
          const InteriorSignChange interior = sampled ? interior_sign_change(p) : InteriorSignChange{};
          const BernsteinIsolation isolation = certain_first_isolation(form, lane_isolation_depth);
          const bool isolated = sampled && !interior.found;
          const bool isolated_none = isolated && isolation.kind == BernsteinIsolation::Kind::none;
          const bool isolated_root = isolated && isolation.kind == BernsteinIsolation::Kind::one;
          const std::string what = "degree " + std::to_string(degree) + " lane " + std::to_string(i);
          // Every lane's samples and halvings, an undecided one's too (the sequence's ray counts
          // them).
          EXPECT_EQ(got.halvings[i], interior.tried + (isolated ? isolation.halvings : 0)) << what;
          switch (got.outcome[i]) {
            case AnyOutcome::none:
              ++none;
              isolated_nones += isolated_none;
              EXPECT_TRUE(variations == 0 || isolated_none) << what;
              EXPECT_EQ(inside[i], 0) << what;
              break;
            case AnyOutcome::root:
              ++root;
              isolated_roots += isolated_root;
              interior_roots += interior.found;
              EXPECT_TRUE(certain_root || interior.found || isolated_root) << what;
              if (certain_root) EXPECT_EQ(inside[i] % 2, 1) << what;
              else EXPECT_GE(inside[i], 1) << what;
              break;
            case AnyOutcome::undecided:
              ++undecided;
              EXPECT_NE(variations, 0) << what;
              EXPECT_FALSE(certain_root || interior.found) << what;
              EXPECT_FALSE(isolated_none || isolated_root) << what;
              break;
          }
        }
      }
    EXPECT_GT(none, 300);
    EXPECT_GT(root, 1000);
    EXPECT_GT(undecided, 50);
    EXPECT_GT(isolated_nones, 50);
    EXPECT_GT(isolated_roots, 50);  // most are found by the interior samples first
    EXPECT_GT(interior_roots, 100);
  }
  hwy::SetSupportedTargetsForTest(0);
}

TEST(PolynomialWide, UnhintedCameraLanesTakeFirstRootsCertificatesAndIsolation) {
  // After the hint, solve's next steps: no root when the Bernstein form certainly has no sign
  // change; with exactly one and a certain sign change between the ends, Illinois from [0, 1];
  // else the Bernstein isolation to lane_isolation_depth (sturm's) — each lane the scalar
  // steps' verdict (certain_first_isolation to that depth), halvings (an undecided lane's too)
  // and refine_sign_change's bracket to the bit.
  for (int64_t target : testing_support::hwy_targets()) {
    hwy::SetSupportedTargetsForTest(target);
    SCOPED_TRACE(hwy::TargetName(target));
    Random rng(5);
    int none = 0, refined = 0, isolated_none = 0, isolated_root = 0, open = 0;
    for (int degree = 1; degree <= RayPolynomial::max_degree; ++degree)
      for (int batch = 0; batch < 40; ++batch) {
        PolynomialLanes lanes{};
        lanes.degree = degree;
        RayPolynomial polys[PolynomialLanes::lanes];
        for (int i = 0; i < PolynomialLanes::lanes; ++i) {
          const double first = rng.uniform() < 0.3 ? 1.5 : rng.uniform(0.01, 0.99);
          polys[i] = i % 2 ? near_pair(rng, degree) : random_polynomial(rng, degree, first);
          for (int k = 0; k <= degree; ++k) lanes.c[k][i] = polys[i].c[static_cast<size_t>(k)];
          lanes.tolerance[i] = 1e-10;
          lanes.active |= 1u << i;
        }
        FirstLanes got;
        certain_first_roots(lanes, got);
        for (int i = 0; i < PolynomialLanes::lanes; ++i) {
          const RayPolynomial& p = polys[i];
          const std::string what = "degree " + std::to_string(degree) + " lane " + std::to_string(i);
          const BernsteinForm form = bernstein_form(p);
          const int variations = certain_variations(form);
          const double end = p(1.0);
          const bool one = variations == 1 && (p.c[0] < 0) != (end < 0) && end != 0 && certain_sign_change(p);
          ASSERT_NE(got.refined.outcome[i], HintedOutcome::scalar) << what;
          const bool got_none = (got.none >> i) & 1u;
          const bool got_root = got.refined.outcome[i] == HintedOutcome::root;
          EvalStats stats;
          if (variations == 0 || one) {
            EXPECT_EQ(got_none, variations == 0) << what;
            ASSERT_EQ(got_root, one) << what;
            EXPECT_EQ(got.halvings[i], 0) << what;
            none += variations == 0;
            if (!one) continue;
            ++refined;
            const Bracket<double> want = refine_sign_change(p, 0.0, 1.0, p.c[0], end, 1e-10, stats);
            EXPECT_EQ(got.refined.bracket[i].a, want.a) << what;
            EXPECT_EQ(got.refined.bracket[i].b, want.b) << what;
            EXPECT_EQ(static_cast<uint64_t>(got.refined.refine_iterations[i]), stats.refine_iterations) << what;
            continue;
          }
          const BernsteinIsolation shallow = certain_first_isolation(form, lane_isolation_depth);
          const BernsteinIsolation deep = certain_first_isolation(form, sturm_isolation_depth);
          if (shallow.kind != BernsteinIsolation::Kind::undecided) {
            EXPECT_EQ(deep.kind, shallow.kind) << what;
            EXPECT_EQ(deep.lo, shallow.lo) << what;
            EXPECT_EQ(deep.hi, shallow.hi) << what;
            EXPECT_EQ(deep.halvings, shallow.halvings) << what;
          }
          if (shallow.kind == BernsteinIsolation::Kind::none) {
            ++isolated_none;
            EXPECT_TRUE(got_none) << what;
            EXPECT_FALSE(got_root) << what;
            EXPECT_EQ(got.halvings[i], shallow.halvings) << what;
            continue;
          }
          const double p_lo = p(shallow.lo), p_hi = p(shallow.hi);
          if (shallow.kind == BernsteinIsolation::Kind::one && (p_lo < 0) != (p_hi < 0) &&
              p_lo != 0 && p_hi != 0) {
            ++isolated_root;
            EXPECT_FALSE(got_none) << what;
            ASSERT_TRUE(got_root) << what;
            EXPECT_EQ(got.halvings[i], shallow.halvings) << what;
            const Bracket<double> want =
                refine_sign_change(p, shallow.lo, shallow.hi, p_lo, p_hi, 1e-10, stats);
            EXPECT_EQ(got.refined.bracket[i].a, want.a) << what;
            EXPECT_EQ(got.refined.bracket[i].b, want.b) << what;
            EXPECT_EQ(static_cast<uint64_t>(got.refined.refine_iterations[i]), stats.refine_iterations) << what;
            continue;
          }
          ++open;  // the sequence's: undecided, or no sign change at the leaf's ends
          EXPECT_FALSE(got_none) << what;
          EXPECT_FALSE(got_root) << what;
          EXPECT_EQ(got.halvings[i], shallow.halvings) << what;
        }
      }
    EXPECT_GT(none, 300);
    EXPECT_GT(refined, 300);
    EXPECT_GT(isolated_none, 300);
    EXPECT_GT(isolated_root, 300);
    EXPECT_GT(open, 100);
  }
  hwy::SetSupportedTargetsForTest(0);
}

// SturmFinder's calls for eight restricted rays at once (the lanes, then the Sturm sequence
// alone for the lanes they leave) against first_root and any_root ray by ray: the same roots to
// the bit and the same counts, on every degree, with close pairs and near misses that the
// isolation to sturm_isolation_depth cannot separate (they build a sequence: `fallbacks`).
TEST(PolynomialWide, RestrictedRaysTogetherAreTheOneRayCalls) {
  const SturmFinder sturm(PolynomialOptions{});
  for (int64_t target : testing_support::hwy_targets()) {
    hwy::SetSupportedTargetsForTest(target);
    SCOPED_TRACE(hwy::TargetName(target));
    Random rng(23);
    uint64_t sequences = 0, hits = 0;
    for (int degree = 2; degree <= RayPolynomial::max_degree; ++degree)
      for (int batch = 0; batch < 20; ++batch) {
        RayPolynomial polys[PolynomialLanes::lanes];
        RayQuery queries[PolynomialLanes::lanes];
        const RayQuery* pointers[PolynomialLanes::lanes];
        for (int i = 0; i < PolynomialLanes::lanes; ++i) {
          const double at = rng.uniform(0.05, 0.9);
          if (i % 3 == 0) {  // two roots 1e-4 … 1e-2 apart: closer than a depth-6 leaf
            std::vector<double> roots = {at, at + std::pow(10.0, rng.uniform(-4, -2))}, complex;
            while (static_cast<int>(roots.size() + 2 * complex.size()) < degree) {
              if (degree - static_cast<int>(roots.size() + 2 * complex.size()) >= 2) complex.push_back(rng.uniform(0.05, 2));
              else roots.push_back(rng.uniform(-2, -0.01));
            }
            polys[i] = from_roots(roots, complex, rng.uniform() < 0.5 ? -1 : 1);
          } else {
            polys[i] = i % 3 == 1 ? near_pair(rng, degree) : random_polynomial(rng, degree, at);
          }
          polys[i].hint = i % 2 ? at + rng.uniform(-0.01, 0.01) : std::numeric_limits<double>::quiet_NaN();
          queries[i].t0 = polys[i].t0;
          queries[i].t1 = polys[i].t0 + polys[i].span;
          queries[i].polynomial = &polys[i];
          pointers[i] = &queries[i];
        }
        std::optional<Root> roots[PolynomialLanes::lanes];
        bool any[PolynomialLanes::lanes];
        EvalStats first_stats[PolynomialLanes::lanes], any_stats[PolynomialLanes::lanes];
        EvalStats* first_pointers[PolynomialLanes::lanes];
        EvalStats* any_pointers[PolynomialLanes::lanes];
        for (int i = 0; i < PolynomialLanes::lanes; ++i)
          first_pointers[i] = &first_stats[i], any_pointers[i] = &any_stats[i];
        sturm.first_roots_restricted(pointers, PolynomialLanes::lanes, roots, first_pointers);
        sturm.any_roots_restricted(pointers, PolynomialLanes::lanes, any, any_pointers);
        for (int i = 0; i < PolynomialLanes::lanes; ++i) {
          const std::string what = "degree " + std::to_string(degree) + " lane " + std::to_string(i);
          EvalStats one_first, one_any;
          const std::optional<Root> want = sturm.first_root(queries[i], one_first);
          ASSERT_EQ(roots[i].has_value(), want.has_value()) << what;
          if (want) {
            EXPECT_EQ(roots[i]->t, want->t) << what;
            EXPECT_EQ(roots[i]->t_err, want->t_err) << what;
            ++hits;
          }
          EXPECT_EQ(to_string(first_stats[i]), to_string(one_first)) << what;
          EXPECT_EQ(any[i], sturm.any_root(queries[i], one_any)) << what;
          EXPECT_EQ(to_string(any_stats[i]), to_string(one_any)) << what;
          sequences += one_first.fallbacks + one_any.fallbacks;
        }
      }
    EXPECT_GT(sequences, 100u);
    EXPECT_GT(hits, 500u);
  }
  hwy::SetSupportedTargetsForTest(0);
}

}  // namespace
}  // namespace zs
