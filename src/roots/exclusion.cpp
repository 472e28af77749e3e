#include "roots/exclusion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "roots/fixed_degree.h"

// GCC's vectoriser turns de Casteljau's in-place halving into 16-byte loads that straddle the
// previous level's two stores, which the CPU cannot forward (measured: 2.4× slower than scalar
// code at degree 12, 5× slower than the unrolled triangle kept in registers): the isolation is
// compiled without it. Same arithmetic either way.
#if defined(__GNUC__) && !defined(__clang__)
#define ZS_SCALAR_LOOPS __attribute__((optimize("no-tree-vectorize")))
#else
#define ZS_SCALAR_LOOPS
#endif

namespace zs {
namespace {

constexpr int cap = RayPolynomial::max_degree + 1;
static_assert(every_degree_max == RayPolynomial::max_degree);

/// ratio[n][i][j] = C(i, j) / C(n, j): b_i = Σ_{j ≤ i} ratio[n][i][j]·a_j. Computed at compile
/// time (IEEE division either way), so a fixed-degree conversion reads constants.
using RatioTable = std::array<std::array<std::array<double, cap>, cap>, cap>;
constexpr RatioTable make_ratio_table() {
  RatioTable ratio{};
  double binomial[cap][cap] = {};
  for (int n = 0; n < cap; ++n) {
    binomial[n][0] = binomial[n][n] = 1;
    for (int k = 1; k < n; ++k) binomial[n][k] = binomial[n - 1][k - 1] + binomial[n - 1][k];
  }
  for (int n = 0; n < cap; ++n)
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= i; ++j)
        ratio[static_cast<size_t>(n)][static_cast<size_t>(i)][static_cast<size_t>(j)] =
            binomial[i][j] / binomial[n][j];
  return ratio;
}
constexpr RatioTable ratio_table = make_ratio_table();

/// b_i = Σ_{j ≤ i} ratio·c_j for degree N (N > 0: the loops unrolled) or p.degree (N = 0), in
/// the same order either way, into f.b; f.clear from Σ|c_k| summed in k's order
/// (roots/polynomial_wide sums it so too).
template <int N>
void convert(const RayPolynomial& p, BernsteinForm& f) {
  const int n = N > 0 ? N : p.degree;
  const auto& ratio = ratio_table[static_cast<size_t>(n)];
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const auto& row = ratio[static_cast<size_t>(i)];
    double s = 0;
    for (int j = 0; j <= i; ++j) s += row[static_cast<size_t>(j)] * p.c[static_cast<size_t>(j)];
    f.b[static_cast<size_t>(i)] = s;
    sum += std::abs(p.c[static_cast<size_t>(i)]);
  }
  f.clear = bernstein_clearance(bernstein_clearance_factor(n), sum);
}

}  // namespace

const double* bernstein_weights(int n, int i) {
  return ratio_table[static_cast<size_t>(n)][static_cast<size_t>(i)].data();
}

BernsteinForm bernstein_form(const RayPolynomial& p) {
  BernsteinForm f;
  f.degree = p.degree;
  with_every_degree(p.degree, [&](auto n) { convert<n()>(p, f); });
  return f;
}

BernsteinForm generic_kernels::bernstein_form(const RayPolynomial& p) {
  BernsteinForm f;
  f.degree = p.degree;
  convert<0>(p, f);
  return f;
}

int certain_variations(const BernsteinForm& f) {
  // b_0 = P(0) = c_0 exactly (no conversion rounds it), so any nonzero b_0 has a certain sign:
  // a ray that starts on a surface (a shadow ray leaving its hit point) has a tiny P(0) and is
  // still decided here, as the Sturm count of the same polynomial would decide it.
  const double clear = f.clear;
  int changes = 0;
  for (int i = 0; i <= f.degree; ++i) {
    const double b = f.b[static_cast<size_t>(i)];
    if (!(std::abs(b) > (i == 0 ? 0.0 : clear))) return -1;
    if (i > 0 && (b < 0) != (f.b[static_cast<size_t>(i - 1)] < 0)) ++changes;
  }
  return changes;
}

int certain_bernstein_variations(const RayPolynomial& p) {
  return certain_variations(bernstein_form(p));
}

namespace {

/// De Casteljau's halving at 1/2 of b[0..n] for degree N = n (N > 0: the loops unrolled, the
/// triangle in registers) or any n (N = 0): left[0..n] gets the left half's coefficients, the
/// first entries of the triangle's levels, and b the right half's, the last ones. Not inlined:
/// three inlined copies per degree took the ASan build's compile of this file from 7 to 22 s,
/// and the call costs nothing measurable.
template <int N>
ZS_SCALAR_LOOPS [[gnu::noinline]] void halve(double* b, double* left, int n_any) {
  constexpr int size = N > 0 ? N + 1 : cap;
  const int n = N > 0 ? N : n_any;
  double w[size];  // a local copy: b and left may be anywhere
  w[0] = b[0];
  for (int i = 1; i <= n; ++i) w[i] = b[i];
  left[0] = w[0];
#pragma GCC unroll 16
  for (int level = 1; level <= n; ++level) {
#pragma GCC unroll 16
    for (int i = 0; i <= n - level; ++i) w[i] = 0.5 * (w[i] + w[i + 1]);
    left[level] = w[0];
  }
  // w[n − level] was last set at `level`: the right half.
  for (int i = 0; i <= n; ++i) b[i] = w[i];
}

template <int N>
ZS_SCALAR_LOOPS void halves_of(const BernsteinForm& f, BernsteinForm& left, BernsteinForm& right) {
  left.degree = right.degree = f.degree;
  right.b = f.b;
  halve<N>(right.b.data(), left.b.data(), f.degree);
  left.clear = right.clear = f.clear;
}

/// certain_first_isolation for degree N = n (N > 0: fixed, the loops unrolled) or any n ≤
/// RayPolynomial::max_degree (N = 0).
template <int N>
ZS_SCALAR_LOOPS BernsteinIsolation isolate(const BernsteinForm& f, int max_depth) {
  constexpr int size = N > 0 ? N + 1 : cap;
  const int n = N > 0 ? N : f.degree;
  constexpr int max_levels = isolation_max_depth;
  max_depth = std::clamp(max_depth, 0, max_levels);
  // A depth-first search, left half first; the right halves wait on a stack, one per level.
  struct Leaf {
    double b[size];
    double lo;
    int depth;
  };
  Leaf stack[max_levels + 1];
  Leaf* leaf = stack;
  for (int i = 0; i <= n; ++i) leaf->b[i] = f.b[static_cast<size_t>(i)];
  leaf->lo = 0;
  leaf->depth = 0;
  const double clear = f.clear;
  int halvings = 0;
  for (;;) {
    double* b = leaf->b;
    bool certain = std::abs(b[0]) > (leaf->lo == 0 ? 0.0 : clear);
    int changes = 0;
    for (int i = 1; i <= n; ++i) {
      certain &= std::abs(b[i]) > clear;
      changes += (b[i] < 0) != (b[i - 1] < 0);
    }
    const double width = std::ldexp(1.0, -leaf->depth);
    if (certain && changes <= 1) {
      if (changes == 1)
        return {BernsteinIsolation::Kind::one, leaf->lo, leaf->lo + width, halvings};
      if (leaf == stack) return {BernsteinIsolation::Kind::none, 0, 0, halvings};
      --leaf;  // the pending right half
      continue;
    }
    if (leaf->depth == max_depth)
      return {BernsteinIsolation::Kind::undecided, leaf->lo, leaf->lo + width, halvings};
    ++halvings;
    Leaf& right = *leaf;
    Leaf& left = *(leaf + 1);
    halve<N>(b, left.b, n);  // b becomes the right half; the left one goes on top
    left.lo = right.lo;
    right.lo += 0.5 * width;
    left.depth = ++right.depth;
    ++leaf;
  }
}

}  // namespace

void bernstein_halves(const BernsteinForm& f, BernsteinForm& left, BernsteinForm& right) {
  with_every_degree(f.degree, [&](auto n) { halves_of<n()>(f, left, right); });
}

void bernstein_halves(double* b, double* left, int n) {
  with_every_degree(n, [&](auto k) { halve<k()>(b, left, n); });
}

void generic_kernels::bernstein_halves(const BernsteinForm& f, BernsteinForm& left,
                                       BernsteinForm& right) {
  halves_of<0>(f, left, right);
}

BernsteinIsolation certain_first_isolation(const BernsteinForm& p, int max_depth) {
  return with_every_degree(p.degree, [&](auto n) { return isolate<n()>(p, max_depth); });
}

BernsteinIsolation generic_kernels::certain_first_isolation(const BernsteinForm& f, int max_depth) {
  return isolate<0>(f, max_depth);
}

BernsteinIsolation certain_first_isolation(const RayPolynomial& p, int max_depth) {
  return certain_first_isolation(bernstein_form(p), max_depth);
}

bool certainly_no_root(const RayPolynomial& p) { return certain_bernstein_variations(p) == 0; }

bool certain_sign_change(const RayPolynomial& p) {
  const double a = p.c[0], b = p(1.0);
  return ((a < 0) != (b < 0)) && std::abs(a) > p.error_bound(0.0) &&
         std::abs(b) > p.error_bound(1.0);
}

}  // namespace zs
