// A test helper for the roots suites: a polynomial in s on [0, 1] built from its roots.
#pragma once

#include <complex>
#include <vector>

#include "roots/restrict.h"

namespace zs::testing_support {

/// P(s) = scale·Π(s − r_i)·Π((s − a)² + b²) for the complex pairs a ± bi, in the monomial basis,
/// as a RayPolynomial on s ∈ [0, 1] (t0 = 0, span = 1).
inline RayPolynomial from_roots(const std::vector<double>& real,
                                const std::vector<std::complex<double>>& pairs = {},
                                double scale = 1) {
  std::vector<double> c{scale};
  auto times = [&c](const std::vector<double>& f) {
    std::vector<double> r(c.size() + f.size() - 1, 0.0);
    for (size_t i = 0; i < c.size(); ++i)
      for (size_t j = 0; j < f.size(); ++j) r[i + j] += c[i] * f[j];
    c = r;
  };
  for (double r : real) times({-r, 1});
  for (auto z : pairs) times({std::norm(z), -2 * z.real(), 1});
  RayPolynomial p;
  p.degree = static_cast<int>(c.size()) - 1;
  for (size_t k = 0; k < c.size(); ++k) p.c[k] = c[k];
  p.t0 = 0;
  p.span = 1;
  return p;
}

}  // namespace zs::testing_support
