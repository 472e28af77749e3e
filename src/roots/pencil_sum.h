// roots/pencil_sum: the line pencils' bivariate Chebyshev sums (roots/pencil) and a camera row's
// univariate ones (roots/coherent) for every coefficient of a ray's polynomial at once, in vector
// lanes through Google Highway (dispatched at run time, as expr/batch_eval); and where a packet's
// shadow rays meet their pencil's fits, one ray a lane.
#pragma once

#include <cstdint>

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

/// The most tiles a pencil is fitted in (LinePencil::max_tiles_per_side squared).
inline constexpr int pencil_max_tiles = 16;

/// What LinePencil::locate reads of its pencil, copied out for pencil_locate: the frame, the
/// grid of tiles, and each tile's fields by tile index (for a vector gather).
struct PencilFrame {
  bool point = true;  ///< Kind::point: lines through `light`; else Kind::direction
  double light[3] = {}, centre[3] = {}, normal[3] = {}, a[3] = {}, b[3] = {};
  double e_length = 1;
  /// The squared sine a query's direction may be off its line by (pencil.cpp's line_tolerance²).
  double tolerance_squared = 0;
  double grid_u0 = 0, grid_u_scale = 1, grid_v0 = 0, grid_v_scale = 1;
  int tiles = 1;  ///< per side, ≥ 1
  alignas(64) double u0[pencil_max_tiles] = {}, u_scale[pencil_max_tiles] = {};
  alignas(64) double v0[pencil_max_tiles] = {}, v_scale[pencil_max_tiles] = {};
  alignas(64) double sigma_c[pencil_max_tiles] = {};
};

/// Up to pencil_max_lines shadow queries, one a lane: origin, direction, [t0, t1].
struct PencilQueries {
  alignas(64) double ox[pencil_max_lines], oy[pencil_max_lines], oz[pencil_max_lines];
  alignas(64) double dx[pencil_max_lines], dy[pencil_max_lines], dz[pencil_max_lines];
  alignas(64) double t0[pencil_max_lines], t1[pencil_max_lines];
};

/// pencil_locate's answer, one query a lane, laid out as pencil_lines takes it.
struct PencilLocated {
  alignas(64) double uh[pencil_max_lines], vh[pencil_max_lines];
  alignas(64) double shift[pencil_max_lines], span[pencil_max_lines];
  alignas(64) int64_t tile[pencil_max_lines];
  unsigned ok = 0;  ///< bit l: lane l is on the pencil and served (its fields then set)
};

/// LinePencil::locate for every lane of `queries` (all pencil_max_lines of them: a lane past
/// the caller's count should hold an empty span, which is refused): the verdict in out.ok and,
/// for the lanes served, the same bits of tile, uh, vh, shift and span — the operations of the
/// scalar locate in its order, glm's dot and cross written out as their sums. Refused lanes get
/// tile 0 and zeros, so pencil_lines may read them.
void pencil_locate(const PencilFrame& frame, const PencilQueries& queries, PencilLocated& out);

}  // namespace zs
