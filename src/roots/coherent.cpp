#include "roots/coherent.h"

#include <cmath>

#include "roots/fixed_degree.h"

namespace zs {

CoherentRestriction::CoherentRestriction(const expr::Tape& field, const AffineRays& rays,
                                         double u0, double u1, double v0, double v1,
                                         double tau_c, EvalStats& stats)
    : n_(field.degree()), tau_c_(tau_c), rays_(rays) {
  if (n_ < 1 || n_ > RayPolynomial::max_degree || !(u1 > u0) || !(v1 > v0)) return;
  const int m = n_ + 1;
  u0_ = u0;
  u_scale_ = 2 / (u1 - u0);
  v0_ = v0;
  v_scale_ = 2 / (v1 - v0);
  // Chebyshev nodes x_a = cos(π(a + ½)/m) and the DCT matrix cos(π i (a + ½)/m).
  std::vector<double> node(static_cast<size_t>(m)), dct(static_cast<size_t>(m * m));
  for (int a = 0; a < m; ++a) {
    node[static_cast<size_t>(a)] = std::cos(M_PI * (a + 0.5) / m);
    for (int i = 0; i < m; ++i)
      dct[static_cast<size_t>(i * m + a)] = (i == 0 ? 1.0 : 2.0) / m * std::cos(M_PI * i * (a + 0.5) / m);
  }
  // Samples q_k(u_a, v_b) by one Jet evaluation per node ray.
  std::vector<double> sample(static_cast<size_t>(m * m * m));  // [(k·m + a)·m + b]
  double c[cap];
  for (int a = 0; a < m; ++a)
    for (int b = 0; b < m; ++b) {
      const double u = u0 + (node[static_cast<size_t>(a)] + 1) / u_scale_;
      const double v = v0 + (node[static_cast<size_t>(b)] + 1) / v_scale_;
      const glm::dvec3 d = rays.direction(u, v);
      const glm::dvec3 o = rays.origin(u, v) + tau_c * d;
      ++stats.evals;
      if (!jet_coefficients(field, o, d, c)) {
        ++stats.nonfinite;
        return;
      }
      for (int k = 0; k < m; ++k) sample[static_cast<size_t>((k * m + a) * m + b)] = c[k];
    }
  // Tensor DCT: first over a (u), then over b (v).
  std::vector<double> half(static_cast<size_t>(m * m * m));  // [(k·m + i)·m + b]
  for (int k = 0; k < m; ++k)
    for (int i = 0; i < m; ++i)
      for (int b = 0; b < m; ++b) {
        double s = 0;
        for (int a = 0; a < m; ++a)
          s += dct[static_cast<size_t>(i * m + a)] * sample[static_cast<size_t>((k * m + a) * m + b)];
        half[static_cast<size_t>((k * m + i) * m + b)] = s;
      }
  t_.assign(static_cast<size_t>(m * m * m), 0.0);
  for (int k = 0; k < m; ++k)
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) {
        double s = 0;
        for (int b = 0; b < m; ++b)
          s += dct[static_cast<size_t>(j * m + b)] * half[static_cast<size_t>((k * m + i) * m + b)];
        t_[static_cast<size_t>((k * m + i) * m + j)] = s;
      }
  valid_ = true;
}

void CoherentRestriction::row(double v, Row& out) const {
  const int m = n_ + 1;
  double tv[cap];
  chebyshev_values((v - v0_) * v_scale_ - 1, n_, tv);
  out.v = v;
  const double* t = t_.data();
  for (int ki = 0; ki < m * m; ++ki) {
    double s = 0;
    for (int j = 0; j < m; ++j) s += t[ki * m + j] * tv[j];
    out.c[static_cast<size_t>(ki)] = s;
  }
}

namespace {

/// q[k] = Σ_i c[k·m + i]·T_i(x), m = n + 1, for degree N (N > 0: the loops unrolled, the same
/// sums in the same order) or n (N = 0).
template <int N>
void row_sums(int n_any, const double* row, double x, double* q) {
  constexpr int cap = CoherentRestriction::cap;
  const int n = N > 0 ? N : n_any;
  const int m = n + 1;
  double tu[cap];
  chebyshev_values(x, n, tu);
  for (int k = 0; k < m; ++k) {
    const double* c = row + k * m;
    double s = 0;
    for (int i = 0; i < m; ++i) s += c[i] * tu[i];
    q[k] = s;
  }
}

/// row_sums, then shift_and_scale, with the degree fixed once per call.
template <int N>
bool restrict_row(int n_any, const double* row, double x, double shift, double span, double* q) {
  row_sums<N>(n_any, row, x, q);
  return shift_and_scale(q, N > 0 ? N : n_any, shift, span);
}

bool restrict_row_any(int n, const double* row, double x, double shift, double span, double* q) {
  return with_fixed_degree(n, [&](auto k) { return restrict_row<k()>(n, row, x, shift, span, q); });
}

}  // namespace

void CoherentRestriction::coefficients(const Row& row, double u, double* q) const {
  row_sums<0>(n_, row.c.data(), (u - u0_) * u_scale_ - 1, q);
}

bool CoherentRestriction::restrict(const Row& row, double u, double tau0, double tau_span,
                                   double t_span, RayPolynomial& p) const {
  // g(σ0 + y) with y = τ_span·s.
  if (!restrict_row_any(n_, row.c.data(), (u - u0_) * u_scale_ - 1, tau0 - tau_c_, tau_span,
                        p.c.data()))
    return false;
  p.t0 = 0;
  p.span = t_span;
  trim_restriction(p, n_);
  return true;
}

}  // namespace zs
