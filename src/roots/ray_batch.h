// roots/ray_batch: g(t) = f(o + t·d) at a block of sample points of one ray at once, through the
// batched tape evaluator (expr/batch_eval) — each value bit for bit what RayFunction<T> gives.
#pragma once

#include <cmath>

#include "core/stats.h"
#include "expr/batch_eval.h"
#include "roots/refine.h"
#include "roots/root_finder.h"

namespace zs {

/// The batched twin of RayFunction<T> (roots/refine.h): the same RayIn<T> origin and direction, the
/// same o + t·d per coordinate, so g(t[l]) is the scalar g(t[l]) in every lane. It counts
/// nothing itself: a caller counts the samples it uses (`count`), so EvalStats stay what the
/// scalar path reports, and evaluations past the first sign change are not counted.
template <class T>
class RayBatch {
 public:
  /// The most lanes a block has (the buffer size a caller needs).
  static constexpr int max_lanes = expr::batch_width_wide;

  explicit RayBatch(const RayQuery& query)
      : field_(*query.field),
        lanes_(field_.empty() ? expr::batch_width_narrow : expr::batch_width_for(field_.program())),
        ray_(query) {}

  /// The lanes of a block for this field: expr::batch_width_for, 8 or 16.
  int lanes() const { return lanes_; }

  /// g[l] = g(t[l]) for l < lanes().
  void operator()(const T* t, T* g) const {
    if (lanes_ == expr::batch_width_wide)
      block<expr::batch_width_wide>(t, g);
    else
      block<expr::batch_width_narrow>(t, g);
  }

  /// g[l] = g(t[l]) for l < expr::batch_width_narrow (8), whatever lanes() is: the block
  /// multisection refines with.
  void narrow(const T* t, T* g) const { block<expr::batch_width_narrow>(t, g); }

  /// What RayFunction counts for one evaluation that gave g.
  static void count(EvalStats& stats, T g) { count_evaluation(stats, g); }

 private:
  template <int N>
  void block(const T* t, T* g) const {
    const RayIn<T>& r = ray_;
    T x[N], y[N], z[N];
    for (int l = 0; l < N; ++l) {
      x[l] = r.ox + t[l] * r.dx;
      y[l] = r.oy + t[l] * r.dy;
      z[l] = r.oz + t[l] * r.dz;
    }
    expr::eval_batch<T, N>(field_, x, y, z, g);
  }

  const expr::Tape& field_;
  int lanes_;
  RayIn<T> ray_;
};

/// Bisection with the lanes: each pass evaluates the 8 points that cut the bracket into 9
/// equal parts in one block (RayBatch::narrow) and keeps the first part that holds a sign
/// change, or reaches a NaN point, as bisect keeps its half (roots/refine.h): g(a) stays a
/// proven sign, and a bracket that converges onto a NaN boundary is no root. 3.2 bits a pass
/// for one block instead of one bit an evaluation; the final bracket is at most `tolerance`
/// wide, as bisection's. When the parts are no longer representable the last bits are bisected.
template <class T>
std::optional<Bracket<T>> multisect(const RayBatch<T>& batch, const RayFunction<T>& g,
                                    Bracket<T> br, const RefineOptions& options, EvalStats& stats) {
  using namespace refine_detail;
  if (auto exact = exact_end(br)) return exact;
  constexpr int n = expr::batch_width_narrow;
  const T tol = stop_width(br, options);
  while (br.b - br.a > tol) {
    const T h = (br.b - br.a) / (n + 1);
    T t[n], v[n];
    for (int l = 0; l < n; ++l) t[l] = br.a + static_cast<T>(l + 1) * h;
    // Points that round onto each other or onto an end: bisection takes the last bits.
    bool distinct = t[0] > br.a && t[n - 1] < br.b;
    for (int l = 1; l < n && distinct; ++l) distinct = t[l] > t[l - 1];
    if (!distinct) return bisect(g, br, options, stats);
    batch.narrow(t, v);
    int l = 0;
    for (; l < n; ++l) {
      RayBatch<T>::count(stats, v[l]);
      ++stats.refine_iterations;
      if (v[l] == 0) return Bracket<T>{t[l], t[l], v[l], v[l]};
      if (std::isnan(v[l]) || !same_sign(v[l], br.ga)) break;
    }
    if (l < n) {
      br.b = t[l], br.gb = v[l];
      if (l > 0) br.a = t[l - 1], br.ga = v[l - 1];
    } else {
      br.a = t[n - 1], br.ga = v[n - 1];
    }
  }
  if (std::isnan(br.gb)) return std::nullopt;  // converged onto a NaN boundary, not a root
  br.spans_nonfinite = false;
  return br;
}

}  // namespace zs
