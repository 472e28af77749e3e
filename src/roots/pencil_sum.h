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

/// The most lines pencil_lines takes at once: the widest vector of doubles (AVX-512).
inline constexpr int pencil_max_lines = 8;

/// For up to pencil_max_lines lines of one fit t (as pencil_sums' t), one line a vector lane:
/// c[k·pencil_max_lines + l] for k ≤ n = line l's q_k — chebyshev_values at uh[l] and vh[l],
/// pencil_sums — then shift_and_scale by shift[l] and span[l]; degrees[l] the degree
/// trim_restriction would leave them (−1 when one is not finite), c itself untrimmed. Each lane
/// with the operations, in the order, that those make for its line alone: the same bits. Every
/// input holds pencil_max_lines values (those of unused lanes are computed with and ignored).
void pencil_lines(const double* t, int n, const double* uh, const double* vh,
                  const double* shift, const double* span, double* c, double* degrees);

/// pencil_lines for the rays of a camera row (roots/coherent): q_k = Σ_i row[i·pencil_lanes(n)
/// + k]·T_i(x[l]), summed in the order of i as lane_sums does, then shifted, scaled and tested
/// for trimming as pencil_lines does; the same bits as those for one ray alone.
void row_lines(const double* row, int n, const double* x, const double* shift, const double* span,
               double* c, double* degrees);

}  // namespace zs
