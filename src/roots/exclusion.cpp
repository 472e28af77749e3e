#include "roots/exclusion.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace zs {
namespace {

constexpr int cap = RayPolynomial::max_degree + 1;

/// ratio[n][i][j] = C(i, j) / C(n, j): b_i = Σ_{j ≤ i} ratio[n][i][j]·a_j.
struct BernsteinTable {
  std::array<std::array<std::array<double, cap>, cap>, cap> ratio{};
  BernsteinTable() {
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
  }
};

const BernsteinTable& table() {
  static const BernsteinTable t;
  return t;
}

}  // namespace

int certain_bernstein_variations(const RayPolynomial& p, double margin) {
  const int n = p.degree;
  const auto& ratio = table().ratio[static_cast<size_t>(n)];
  double b[cap];
  double largest = 0;
  for (int i = 0; i <= n; ++i) {
    const auto& row = ratio[static_cast<size_t>(i)];
    double s = 0;
    for (int j = 0; j <= i; ++j) s += row[static_cast<size_t>(j)] * p.c[static_cast<size_t>(j)];
    b[i] = s;
    largest = std::max(largest, std::abs(s));
  }
  // b_0 = P(0) = c_0 exactly (no conversion rounds it), so any nonzero b_0 has a certain sign:
  // a ray that starts on a surface (a shadow ray leaving its hit point) has a tiny P(0) and is
  // still decided here, as the Sturm count of the same polynomial would decide it.
  const double clear = margin * largest;
  int changes = 0;
  for (int i = 0; i <= n; ++i) {
    if (!(std::abs(b[i]) > (i == 0 ? 0.0 : clear))) return -1;
    if (i > 0 && (b[i] < 0) != (b[i - 1] < 0)) ++changes;
  }
  return changes;
}

bool certainly_no_root(const RayPolynomial& p, double margin) {
  return certain_bernstein_variations(p, margin) == 0;
}

bool certain_sign_change(const RayPolynomial& p) {
  const double a = p.c[0], b = p(1.0);
  return ((a < 0) != (b < 0)) && std::abs(a) > p.error_bound(0.0) &&
         std::abs(b) > p.error_bound(1.0);
}

}  // namespace zs
