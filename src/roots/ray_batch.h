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

}  // namespace zs
