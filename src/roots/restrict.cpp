#include "roots/restrict.h"

#include <cmath>

#include "math/jet.h"

namespace zs {
namespace {

constexpr double unit_roundoff = std::numeric_limits<double>::epsilon() / 2;

template <int N>
bool restrict_with(const expr::Tape& tape, const glm::dvec3& o, const glm::dvec3& d, double* c) {
  using J = Jet<double, N>;
  const J r = tape.eval<J>(J::line(o.x, d.x), J::line(o.y, d.y), J::line(o.z, d.z));
  for (int k = 0; k <= N; ++k) {
    if (!std::isfinite(r.c[k])) return false;
    c[k] = r.c[k];
  }
  return true;
}

}  // namespace

int jet_size_for_degree(int degree) {
  if (degree < 0) return 0;
  for (int n : {2, 4, 6, 8, 12, 16})
    if (degree <= n) return n;
  return 0;
}

double RayPolynomial::error_bound(double s) const {
  const double as = std::abs(s);
  double m = std::abs(c[static_cast<size_t>(degree)]);
  for (int k = degree - 1; k >= 0; --k) m = m * as + std::abs(c[static_cast<size_t>(k)]);
  const double n = 2.0 * degree + 1;
  const double gamma = n * unit_roundoff / (1 - n * unit_roundoff);
  return 2 * gamma * m + std::numeric_limits<double>::min();
}

double RayPolynomial::derivative(double s) const {
  if (degree == 0) return 0;
  double r = degree * c[static_cast<size_t>(degree)];
  for (int k = degree - 1; k >= 1; --k) r = r * s + k * c[static_cast<size_t>(k)];
  return r;
}

bool jet_coefficients(const expr::Tape& field, const glm::dvec3& o, const glm::dvec3& d,
                      double* c) {
  switch (jet_size_for_degree(field.degree())) {
    case 2: return restrict_with<2>(field, o, d, c);
    case 4: return restrict_with<4>(field, o, d, c);
    case 6: return restrict_with<6>(field, o, d, c);
    case 8: return restrict_with<8>(field, o, d, c);
    case 12: return restrict_with<12>(field, o, d, c);
    case 16: return restrict_with<16>(field, o, d, c);
    default: return false;
  }
}

void trim_restriction(RayPolynomial& p, int degree) {
  // Leading terms that cannot change P by more than its rounding anywhere on [0, 1] are zero in
  // all but name (an axis-parallel ray through a cylinder, a quartic's vanishing s⁴ term): drop
  // them, so the solvers never divide by noise.
  double total = 0;
  for (int k = 0; k <= degree; ++k) total += std::abs(p.c[static_cast<size_t>(k)]);
  p.degree = degree;
  while (p.degree > 0 &&
         std::abs(p.c[static_cast<size_t>(p.degree)]) <= 64 * unit_roundoff * total) {
    p.c[static_cast<size_t>(p.degree)] = 0;
    --p.degree;
  }
  for (int k = p.degree + 1; k <= RayPolynomial::max_degree; ++k) p.c[static_cast<size_t>(k)] = 0;
}

std::optional<RayPolynomial> restrict_to_ray(const RayQuery& q, EvalStats& stats) {
  if (q.polynomial) {
    ++stats.coherent;
    return *q.polynomial;
  }
  const int degree = q.field ? q.field->degree() : -1;
  const int n = jet_size_for_degree(degree);
  const double span = q.t1 - q.t0;
  if (n == 0 || !(span > 0)) return std::nullopt;
  RayPolynomial p;
  p.t0 = q.t0;
  p.span = span;
  // x(s) = (o + t0·d) + s·(span·d): the jet variable is the rescaled parameter s.
  const glm::dvec3 o = q.origin + q.t0 * q.direction;
  const glm::dvec3 d = span * q.direction;
  ++stats.evals;
  if (!jet_coefficients(*q.field, o, d, p.c.data())) {
    ++stats.nonfinite;
    return std::nullopt;
  }
  trim_restriction(p, degree);
  return p;
}

}  // namespace zs
