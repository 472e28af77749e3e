// roots/pencil_sum: the line pencils' bivariate Chebyshev sums (roots/pencil) and a camera row's
// univariate ones (roots/coherent) for every coefficient of a ray's polynomial at once, in vector
// lanes through Google Highway (dispatched at run time, as expr/batch_eval).
#pragma once

namespace zs {

/// The k of a fit's term side by side: n + 1 rounded up to 8, so that every Highway target's
/// vector of doubles (2, 4 or 8 lanes) divides it.
constexpr int pencil_lanes(int n) { return (n + 8) / 8 * 8; }

/// sums[k] = Σ_{i ≤ n} T_i·(Σ_{j ≤ n − i} t_ijk·T_j) for k < pencil_lanes(n), with t the fit laid
/// out by (i, j) in that order, pencil_lanes(n) values of k each, tu[i] = T_i(û), tv[j] = T_j(v̂).
/// Each sum in that order, j within i, one IEEE multiply and add a term (no FMA): the bits of
/// the same loops run for one k at a time.
void pencil_sums(const double* t, int n, const double* tu, const double* tv, double* sums);

/// sums[x] = Σ_{i ≤ n} c[i·width + x]·w[i] for x < width (a multiple of 8): a camera row's
/// coefficients of every k at once (roots/coherent, width pencil_lanes(n)), or the row itself
/// from the fit (width (n + 1)·pencil_lanes(n)). Each sum from 0 in the order of i, one IEEE
/// multiply and add a term: the bits of the loop over i run for one x at a time.
void lane_sums(const double* c, int n, int width, const double* w, double* sums);

}  // namespace zs
