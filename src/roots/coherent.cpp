#include "roots/coherent.h"

#include <algorithm>
#include <cmath>
#include <limits>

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
  const int lanes = pencil_lanes(n_);
  by_j_.assign(static_cast<size_t>(m * m * lanes), 0.0);
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i)
      for (int k = 0; k < m; ++k)
        by_j_[static_cast<size_t>((j * m + i) * lanes + k)] = t_[static_cast<size_t>((k * m + i) * m + j)];
  valid_ = true;
}

void CoherentRestriction::row(double v, Row& out) const {
  double tv[cap];
  chebyshev_values((v - v0_) * v_scale_ - 1, n_, tv);
  out.v = v;
  lane_sums(by_j_.data(), n_, (n_ + 1) * pencil_lanes(n_), tv, out.c.data());
}

namespace {

/// shift_and_scale of c[0..N] (a local array: the Taylor shift's chain of multiply-adds stays
/// in registers), then trim_restriction's trimming, written into p.c and p.degree: the same
/// operations in the same order as those two on p.
template <int N>
[[gnu::always_inline]] inline bool finish(double* c, double shift, double span, RayPolynomial& p) {
  // Every index a constant once unrolled, so that c lives in registers.
#pragma GCC unroll 16
  for (int i = 0; i < N; ++i)
#pragma GCC unroll 16
    for (int k = N - 1; k >= i; --k) c[k] += shift * c[k + 1];
  double scale = 1;
  bool finite = true;
#pragma GCC unroll 17
  for (int k = 0; k <= N; ++k) {
    c[k] *= scale;
    finite &= std::isfinite(c[k]);
    scale *= span;
  }
  if (!finite) return false;
  constexpr double unit_roundoff = std::numeric_limits<double>::epsilon() / 2;
  double total = 0;
#pragma GCC unroll 17
  for (int k = 0; k <= N; ++k) total += std::abs(c[k]);
  const double negligible = 64 * unit_roundoff * total;
  // trim_restriction's loop: the leading terms down to the first that is not negligible.
  int degree = N;
  bool trimming = true;
#pragma GCC unroll 16
  for (int k = N; k > 0; --k) {
    trimming = trimming && std::abs(c[k]) <= negligible;
    degree -= trimming;
  }
#pragma GCC unroll 17
  for (int k = 0; k <= N; ++k) p.c[static_cast<size_t>(k)] = k <= degree ? c[k] : 0.0;
  for (int k = N + 1; k <= RayPolynomial::max_degree; ++k) p.c[static_cast<size_t>(k)] = 0;
  p.degree = degree;
  return true;
}

/// The lowest degree whose pixel sums run in vector lanes (lane_sums): measured on Barth's
/// octic 3 % of the render's CPU faster than the unrolled loops below, on the sextic (one
/// vector of k) 0.4 % slower.
constexpr int lane_sums_degree = 8;

/// q[k] = Σ_i row[i·lanes + k]·T_i(x) for degree N (the loops unrolled, the sums in lane_sums'
/// order), then finish.
template <int N>
bool restrict_fixed(const double* row, double x, double shift, double span, RayPolynomial& p) {
  constexpr int lanes = pencil_lanes(N);
  double tu[N + 1], c[N + 1];
  chebyshev_values(x, N, tu);
  for (int k = 0; k <= N; ++k) {
    double s = 0;
    for (int i = 0; i <= N; ++i) s += row[i * lanes + k] * tu[i];
    c[k] = s;
  }
  return finish<N>(c, shift, span, p);
}

}  // namespace

bool shifted_restriction(const double* c, int n, double shift, double span, RayPolynomial& p) {
  return with_fixed_degree(n, [&](auto k) {
    if constexpr (k() > 0) {
      double local[k() + 1];
      std::copy(c, c + k() + 1, local);
      return finish<k()>(local, shift, span, p);
    } else {
      std::copy(c, c + n + 1, p.c.begin());
      if (!shift_and_scale(p.c.data(), n, shift, span)) return false;
      trim_restriction(p, n);
      return true;
    }
  });
}

void CoherentRestriction::coefficients(const Row& row, double u, double* q) const {
  double tu[cap];
  chebyshev_values((u - u0_) * u_scale_ - 1, n_, tu);
  lane_sums(row.c.data(), n_, pencil_lanes(n_), tu, q);
}

bool CoherentRestriction::restrict(const Row& row, double u, double tau0, double tau_span,
                                   double t_span, RayPolynomial& p) const {
  // g(σ0 + y) with y = τ_span·s.
  const double x = (u - u0_) * u_scale_ - 1, shift = tau0 - tau_c_;
  bool finite = false;
  if (n_ >= lane_sums_degree || n_ < fixed_degree_min) {
    alignas(64) double q[row_lanes];
    coefficients(row, u, q);
    finite = shifted_restriction(q, n_, shift, tau_span, p);
  } else {
    finite = with_fixed_degree(n_, [&](auto k) {
      if constexpr (k() > 0) return restrict_fixed<k()>(row.c.data(), x, shift, tau_span, p);
      else return false;  // not reached: n_ is one of the fixed degrees
    });
  }
  if (!finite) return false;
  p.t0 = 0;
  p.span = t_span;
  return true;
}

void CoherentRestriction::restrict_many(const Row& row, int count, const double* u,
                                        const double* tau0, const double* tau_span,
                                        const double* t_span, RayPolynomial* const* p,
                                        bool* ok) const {
  alignas(64) double x[pencil_max_lines] = {}, shift[pencil_max_lines] = {};
  alignas(64) double span[pencil_max_lines] = {};
  for (int l = 0; l < count; ++l) {
    x[l] = (u[l] - u0_) * u_scale_ - 1;
    shift[l] = tau0[l] - tau_c_;
    span[l] = tau_span[l];
  }
  alignas(64) double c[cap * pencil_max_lines];
  alignas(64) double degrees[pencil_max_lines];
  row_lines(row.c.data(), n_, x, shift, span, c, degrees);
  for (int l = 0; l < count; ++l) {
    RayPolynomial& q = *p[l];
    if (!(ok[l] = lane_restriction(c, degrees, l, q))) continue;
    q.t0 = 0;
    q.span = t_span[l];
  }
}

}  // namespace zs
