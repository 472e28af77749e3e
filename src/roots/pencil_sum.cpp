// roots/pencil_sum: the pencils' sums over (i, j) with the k in vector lanes, up to four vectors
// of them in registers at once. Compiled once per Highway target (hwy/foreach_target.h) and
// dispatched at run time, as expr/batch_eval.cpp.
#include "roots/pencil_sum.h"

#include <algorithm>

#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS HWY_SSSE3  // as expr/batch_eval.cpp
#endif

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "roots/pencil_sum.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace zs {
namespace HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;
using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;

/// The sums of G vectors of k starting at t's lane `first`, `lanes` a term.
template <int G>
HWY_INLINE void SumGroup(const double* t, int n, int lanes, int first, const double* tu,
                         const double* tv, double* sums) {
  const D d;
  const int L = static_cast<int>(hn::Lanes(d));
  V sum[G];
  for (int g = 0; g < G; ++g) sum[g] = hn::Zero(d);
  t += first;
  for (int i = 0; i <= n; ++i) {
    V row[G];
    for (int g = 0; g < G; ++g) row[g] = hn::Zero(d);
    for (int j = 0; j <= n - i; ++j, t += lanes) {
      const V w = hn::Set(d, tv[j]);
      for (int g = 0; g < G; ++g) row[g] = hn::Add(row[g], hn::Mul(hn::LoadU(d, t + g * L), w));
    }
    const V w = hn::Set(d, tu[i]);
    for (int g = 0; g < G; ++g) sum[g] = hn::Add(sum[g], hn::Mul(row[g], w));
  }
  for (int g = 0; g < G; ++g) hn::StoreU(sum[g], d, sums + first + g * L);
}

/// The sums of G vectors of lanes starting at c's lane `first`, `lanes` a term.
template <int G>
HWY_INLINE void RowGroup(const double* c, int n, int lanes, int first, const double* tu,
                          double* sums) {
  const D d;
  const int L = static_cast<int>(hn::Lanes(d));
  V sum[G];
  for (int g = 0; g < G; ++g) sum[g] = hn::Zero(d);
  c += first;
  for (int i = 0; i <= n; ++i, c += lanes) {
    const V w = hn::Set(d, tu[i]);
    for (int g = 0; g < G; ++g) sum[g] = hn::Add(sum[g], hn::Mul(hn::LoadU(d, c + g * L), w));
  }
  for (int g = 0; g < G; ++g) hn::StoreU(sum[g], d, sums + first + g * L);
}

}  // namespace

void PencilSumsRow(const double* c, int n, int width, const double* w, double* sums) {
  const int L = static_cast<int>(hn::Lanes(D()));
  for (int first = 0; first < width;) {
    switch (std::min((width - first) / L, 4)) {
      case 1: RowGroup<1>(c, n, width, first, w, sums); first += L; break;
      case 2: RowGroup<2>(c, n, width, first, w, sums); first += 2 * L; break;
      case 3: RowGroup<3>(c, n, width, first, w, sums); first += 3 * L; break;
      default: RowGroup<4>(c, n, width, first, w, sums); first += 4 * L; break;
    }
  }
}

void PencilSums(const double* t, int n, const double* tu, const double* tv, double* sums) {
  const int lanes = pencil_lanes(n);
  const int L = static_cast<int>(hn::Lanes(D()));
  for (int first = 0; first < lanes;) {
    switch (std::min((lanes - first) / L, 4)) {
      case 1: SumGroup<1>(t, n, lanes, first, tu, tv, sums); first += L; break;
      case 2: SumGroup<2>(t, n, lanes, first, tu, tv, sums); first += 2 * L; break;
      case 3: SumGroup<3>(t, n, lanes, first, tu, tv, sums); first += 3 * L; break;
      default: SumGroup<4>(t, n, lanes, first, tu, tv, sums); first += 4 * L; break;
    }
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace zs
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace zs {

HWY_EXPORT(PencilSums);
HWY_EXPORT(PencilSumsRow);

void pencil_sums(const double* t, int n, const double* tu, const double* tv, double* sums) {
  HWY_DYNAMIC_DISPATCH(PencilSums)(t, n, tu, tv, sums);
}

void lane_sums(const double* c, int n, int width, const double* w, double* sums) {
  HWY_DYNAMIC_DISPATCH(PencilSumsRow)(c, n, width, w, sums);
}

}  // namespace zs
#endif  // HWY_ONCE
