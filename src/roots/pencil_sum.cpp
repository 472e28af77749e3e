// roots/pencil_sum: the pencils' sums over (i, j) with the k in vector lanes, up to four vectors
// of them in registers at once; and a packet's shadow rays located on their pencil, a ray a lane.
// Compiled once per Highway target (hwy/foreach_target.h) and dispatched at run time, as
// expr/batch_eval.cpp.
#include "roots/pencil_sum.h"

#include <algorithm>
#include <limits>
#include <type_traits>

#include "roots/fixed_degree.h"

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

/// T_0 … T_n at x in every lane, as chebyshev_values for each.
HWY_INLINE void Chebyshev(V x, int n, V* t) {
  const D d;
  t[0] = hn::Set(d, 1.0);
  if (n >= 1) t[1] = x;
  const V two_x = hn::Mul(hn::Set(d, 2.0), x);
  for (int i = 2; i <= n; ++i) t[i] = hn::Sub(hn::Mul(two_x, t[i - 1]), t[i - 2]);
}

/// q[g] for the G coefficients k0 … k0 + G − 1 of every lane's line: SumGroup's sums, with the
/// lines in the lanes instead of the k (each term's value broadcast).
template <int G>
HWY_INLINE void LineGroup(const double* t, int n, int lanes, int k0, const V* tu, const V* tv,
                          V* q) {
  const D d;
  V sum[G];
  for (int g = 0; g < G; ++g) sum[g] = hn::Zero(d);
  t += k0;
  for (int i = 0; i <= n; ++i) {
    V row[G];
    for (int g = 0; g < G; ++g) row[g] = hn::Zero(d);
    for (int j = 0; j <= n - i; ++j, t += lanes)
      for (int g = 0; g < G; ++g) row[g] = hn::Add(row[g], hn::Mul(hn::Set(d, t[g]), tv[j]));
    for (int g = 0; g < G; ++g) sum[g] = hn::Add(sum[g], hn::Mul(row[g], tu[i]));
  }
  for (int g = 0; g < G; ++g) q[g] = sum[g];
}

/// shift_and_scale of every lane's q[0..n] by its shift and span, then trim_restriction's test
/// (finite; the degree once the leading terms negligible against Σ|q_k|, summed in the order
/// of k, are dropped), each lane with the operations of those for it alone: c and degrees at
/// lane `first` on.
HWY_INLINE void Finish(V* q, int n, int first, const double* shift, const double* span, double* c,
                       double* degrees) {
  const D d;
  const V s = hn::LoadU(d, shift + first), w = hn::LoadU(d, span + first);
  for (int i = 0; i < n; ++i)
    for (int k = n - 1; k >= i; --k) q[k] = hn::Add(q[k], hn::Mul(s, q[k + 1]));
  V scale = hn::Set(d, 1.0);
  for (int k = 0; k <= n; ++k) {
    q[k] = hn::Mul(q[k], scale);
    scale = hn::Mul(scale, w);
  }
  auto finite = hn::IsFinite(q[0]);
  V total = hn::Zero(d);
  for (int k = 0; k <= n; ++k) {
    finite = hn::And(finite, hn::IsFinite(q[k]));
    total = hn::Add(total, hn::Abs(q[k]));
  }
  constexpr double unit_roundoff = std::numeric_limits<double>::epsilon() / 2;
  const V negligible = hn::Mul(hn::Set(d, 64 * unit_roundoff), total);
  auto trimming = hn::FirstN(d, pencil_max_lines);
  V degree = hn::Set(d, n);
  for (int k = n; k > 0; --k) {
    trimming = hn::And(trimming, hn::Le(hn::Abs(q[k]), negligible));
    degree = hn::Sub(degree, hn::IfThenElseZero(trimming, hn::Set(d, 1.0)));
  }
  hn::StoreU(hn::IfThenElse(finite, degree, hn::Set(d, -1.0)), d, degrees + first);
  for (int k = 0; k <= n; ++k) hn::StoreU(q[k], d, c + k * pencil_max_lines + first);
}

/// pencil_lines for the lanes from `first`, degree N (N = 0: n at run time).
template <int N>
HWY_INLINE void Lines(const double* t, int n_run, int first, const double* uh, const double* vh,
                      const double* shift, const double* span, double* c, double* degrees) {
  const D d;
  const int n = N > 0 ? N : n_run;
  constexpr int size = (N > 0 ? N : 16) + 1;
  const int lanes = pencil_lanes(n);
  V tu[size], tv[size], q[size];
  Chebyshev(hn::LoadU(d, uh + first), n, tu);
  Chebyshev(hn::LoadU(d, vh + first), n, tv);
  // The k in as few groups as keep a group's 2·G accumulators and the n + 1 T_i(u) within 26
  // of AVX-512's 32 vector registers, as even as they come (one group of 7 for n = 6, 5 + 4 for
  // n = 8, 5 + 5 + 3 for n = 12). Groups of 8 (8 + 5 for n = 12) left GCC one row accumulator
  // short of a register, stored and reloaded at every term: a fifth of the kernel's samples on
  // that one add; 7 + 6 still spilled one. Each q_k's sum is the same either way.
  // pencil/lines/<n> in zs_bench_roots (bench/README.md).
  const int widest = std::clamp((26 - (n + 1)) / 2, 1, 8);
  const int groups = (n + widest) / widest, group = (n + groups) / groups;
  // Only groups that fit q are compiled: a fixed degree's switch would otherwise hold wider
  // ones it never takes, which GCC's -Warray-bounds reports.
  auto line_group = [&](auto width, int k0) {
    if constexpr (width() <= size) LineGroup<width()>(t, n, lanes, k0, tu, tv, q + k0);
  };
  for (int k0 = 0; k0 <= n; k0 += group) {
    switch (std::min(n + 1 - k0, group)) {
      case 1: line_group(std::integral_constant<int, 1>{}, k0); break;
      case 2: line_group(std::integral_constant<int, 2>{}, k0); break;
      case 3: line_group(std::integral_constant<int, 3>{}, k0); break;
      case 4: line_group(std::integral_constant<int, 4>{}, k0); break;
      case 5: line_group(std::integral_constant<int, 5>{}, k0); break;
      case 6: line_group(std::integral_constant<int, 6>{}, k0); break;
      case 7: line_group(std::integral_constant<int, 7>{}, k0); break;
      default: line_group(std::integral_constant<int, 8>{}, k0); break;
    }
  }
  Finish(q, n, first, shift, span, c, degrees);
}

/// row_lines for the lanes from `first`, degree N (N = 0: n at run time): each q_k the sum over
/// i, in that order, of row[i·lanes + k]·T_i(x), as lane_sums (and restrict_fixed) make it.
template <int N>
HWY_INLINE void RowLines(const double* row, int n_run, int first, const double* x,
                         const double* shift, const double* span, double* c, double* degrees) {
  const D d;
  const int n = N > 0 ? N : n_run;
  constexpr int size = (N > 0 ? N : 16) + 1;
  const int lanes = pencil_lanes(n);
  V tu[size], q[size];
  Chebyshev(hn::LoadU(d, x + first), n, tu);
  for (int k = 0; k <= n; ++k) q[k] = hn::Zero(d);
  for (int i = 0; i <= n; ++i)
    for (int k = 0; k <= n; ++k)
      q[k] = hn::Add(q[k], hn::Mul(hn::Set(d, row[i * lanes + k]), tu[i]));
  Finish(q, n, first, shift, span, c, degrees);
}

/// glm::dot of two vectors of three lanes each: (x·x′ + y·y′) + z·z′.
HWY_INLINE V Dot(V ax, V ay, V az, V bx, V by, V bz) {
  return hn::Add(hn::Add(hn::Mul(ax, bx), hn::Mul(ay, by)), hn::Mul(az, bz));
}

/// pencil_locate for the lanes from `first`, a point pencil or a direction's: LinePencil::locate
/// with every test's verdict anded into one mask instead of returning early (the values it
/// computes for a refused lane are never stored).
template <bool kPoint>
HWY_INLINE void Locate(const PencilFrame& f, const PencilQueries& q, int first,
                       PencilLocated& out) {
  const D d;
  const hn::RebindToSigned<D> di;
  const V ox = hn::LoadU(d, q.ox + first), oy = hn::LoadU(d, q.oy + first);
  const V oz = hn::LoadU(d, q.oz + first);
  const V dx = hn::LoadU(d, q.dx + first), dy = hn::LoadU(d, q.dy + first);
  const V dz = hn::LoadU(d, q.dz + first);
  const V t0 = hn::LoadU(d, q.t0 + first);
  const V span = hn::Sub(hn::LoadU(d, q.t1 + first), t0);
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0);
  auto ok = hn::Gt(span, zero);
  const V nx = hn::Set(d, f.normal[0]), ny = hn::Set(d, f.normal[1]), nz = hn::Set(d, f.normal[2]);
  const V ax = hn::Set(d, f.a[0]), ay = hn::Set(d, f.a[1]), az = hn::Set(d, f.a[2]);
  const V bx = hn::Set(d, f.b[0]), by = hn::Set(d, f.b[1]), bz = hn::Set(d, f.b[2]);
  const V e_length = hn::Set(d, f.e_length);
  const V dn = Dot(dx, dy, dz, nx, ny, nz);
  const V dd = Dot(dx, dy, dz, dx, dy, dz);
  // oc: the origin from the centre (locate's oc for a point, r for a direction).
  const V ocx = hn::Sub(ox, hn::Set(d, f.centre[0]));
  const V ocy = hn::Sub(oy, hn::Set(d, f.centre[1]));
  const V ocz = hn::Sub(oz, hn::Set(d, f.centre[2]));
  V u, v, sigma0;
  if constexpr (kPoint) {
    const V rx = hn::Sub(ox, hn::Set(d, f.light[0]));
    const V ry = hn::Sub(oy, hn::Set(d, f.light[1]));
    const V rz = hn::Sub(oz, hn::Set(d, f.light[2]));
    // glm::cross(d, r)
    const V offx = hn::Sub(hn::Mul(dy, rz), hn::Mul(ry, dz));
    const V offy = hn::Sub(hn::Mul(dz, rx), hn::Mul(rz, dx));
    const V offz = hn::Sub(hn::Mul(dx, ry), hn::Mul(rx, dy));
    const V rr = Dot(rx, ry, rz, rx, ry, rz);
    const V bound = hn::Mul(hn::Mul(hn::Set(d, f.tolerance_squared), dd), rr);
    ok = hn::And(ok, hn::Le(Dot(offx, offy, offz, offx, offy, offz), bound));
    const V along = Dot(ocx, ocy, ocz, nx, ny, nz);
    const V h = hn::Add(e_length, along);
    ok = hn::And(ok, hn::Gt(h, zero));
    const V scale = hn::Div(e_length, h);
    u = hn::Mul(Dot(ocx, ocy, ocz, ax, ay, az), scale);
    v = hn::Mul(Dot(ocx, ocy, ocz, bx, by, bz), scale);
    sigma0 = hn::Div(along, e_length);
  } else {
    // glm::cross(d, ê)
    const V offx = hn::Sub(hn::Mul(dy, nz), hn::Mul(ny, dz));
    const V offy = hn::Sub(hn::Mul(dz, nx), hn::Mul(nz, dx));
    const V offz = hn::Sub(hn::Mul(dx, ny), hn::Mul(nx, dy));
    const V bound = hn::Mul(hn::Set(d, f.tolerance_squared), dd);
    ok = hn::And(ok, hn::Le(Dot(offx, offy, offz, offx, offy, offz), bound));
    u = Dot(ocx, ocy, ocz, ax, ay, az);
    v = Dot(ocx, ocy, ocz, bx, by, bz);
    sigma0 = hn::Div(Dot(ocx, ocy, ocz, nx, ny, nz), e_length);
  }
  const V fu = hn::Mul(hn::Sub(u, hn::Set(d, f.grid_u0)), hn::Set(d, f.grid_u_scale));
  const V fv = hn::Mul(hn::Sub(v, hn::Set(d, f.grid_v0)), hn::Set(d, f.grid_v_scale));
  const V minus_one = hn::Set(d, -1.0), past = hn::Set(d, static_cast<double>(f.tiles + 1));
  ok = hn::And(ok, hn::And(hn::And(hn::Gt(fu, minus_one), hn::Lt(fu, past)),
                           hn::And(hn::Gt(fv, minus_one), hn::Lt(fv, past))));
  V u0, u_scale, v0, v_scale, sigma_c;
  auto tile = hn::Zero(di);
  if (f.tiles == 1) {
    u0 = hn::Set(d, f.u0[0]);
    u_scale = hn::Set(d, f.u_scale[0]);
    v0 = hn::Set(d, f.v0[0]);
    v_scale = hn::Set(d, f.v_scale[0]);
    sigma_c = hn::Set(d, f.sigma_c[0]);
  } else {
    // clamp(int(fu), 0, tiles − 1) in doubles, exact for these small integers: fu > −1 where
    // served, so truncation is the floor once clamped. A refused lane (fu perhaps NaN) takes
    // tile 0, so that the gathers stay within the tiles.
    const V last = hn::Set(d, static_cast<double>(f.tiles - 1));
    const V iu = hn::Min(hn::Max(hn::Trunc(hn::IfThenElseZero(ok, fu)), zero), last);
    const V iv = hn::Min(hn::Max(hn::Trunc(hn::IfThenElseZero(ok, fv)), zero), last);
    tile = hn::ConvertTo(di, hn::Add(hn::Mul(iv, hn::Set(d, static_cast<double>(f.tiles))), iu));
    u0 = hn::GatherIndex(d, f.u0, tile);
    u_scale = hn::GatherIndex(d, f.u_scale, tile);
    v0 = hn::GatherIndex(d, f.v0, tile);
    v_scale = hn::GatherIndex(d, f.v_scale, tile);
    sigma_c = hn::GatherIndex(d, f.sigma_c, tile);
  }
  const V uh = hn::Sub(hn::Mul(hn::Sub(u, u0), u_scale), one);
  const V vh = hn::Sub(hn::Mul(hn::Sub(v, v0), v_scale), one);
  ok = hn::And(ok, hn::And(hn::Le(hn::Abs(uh), one), hn::Le(hn::Abs(vh), one)));
  const V rate = hn::Div(dn, e_length);
  hn::StoreU(hn::IfThenElseZero(ok, uh), d, out.uh + first);
  hn::StoreU(hn::IfThenElseZero(ok, vh), d, out.vh + first);
  hn::StoreU(hn::IfThenElseZero(ok, hn::Add(hn::Sub(sigma0, sigma_c), hn::Mul(t0, rate))), d,
             out.shift + first);
  hn::StoreU(hn::IfThenElseZero(ok, hn::Mul(span, rate)), d, out.span + first);
  hn::StoreU(hn::IfThenElseZero(hn::RebindMask(di, ok), tile), di, out.tile + first);
  uint8_t bits[8] = {};
  hn::StoreMaskBits(d, ok, bits);
  out.ok |= static_cast<unsigned>(bits[0]) << first;
}

}  // namespace

void PencilLocate(const PencilFrame& frame, const PencilQueries& queries, PencilLocated& out) {
  const int L = static_cast<int>(hn::Lanes(D()));
  out.ok = 0;
  for (int first = 0; first < pencil_max_lines; first += L) {
    if (frame.point) Locate<true>(frame, queries, first, out);
    else Locate<false>(frame, queries, first, out);
  }
}

void PencilLines(const double* t, int n, const double* uh, const double* vh, const double* shift,
                 const double* span, double* c, double* degrees) {
  const int L = static_cast<int>(hn::Lanes(D()));
  for (int first = 0; first < pencil_max_lines; first += L)
    with_every_degree(n, [&](auto k) { Lines<k()>(t, n, first, uh, vh, shift, span, c, degrees); });
}

void PencilRowLines(const double* row, int n, const double* x, const double* shift,
                    const double* span, double* c, double* degrees) {
  const int L = static_cast<int>(hn::Lanes(D()));
  for (int first = 0; first < pencil_max_lines; first += L)
    with_every_degree(n, [&](auto k) { RowLines<k()>(row, n, first, x, shift, span, c, degrees); });
}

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
HWY_EXPORT(PencilLines);
HWY_EXPORT(PencilRowLines);
HWY_EXPORT(PencilLocate);

void pencil_sums(const double* t, int n, const double* tu, const double* tv, double* sums) {
  HWY_DYNAMIC_DISPATCH(PencilSums)(t, n, tu, tv, sums);
}

void lane_sums(const double* c, int n, int width, const double* w, double* sums) {
  HWY_DYNAMIC_DISPATCH(PencilSumsRow)(c, n, width, w, sums);
}

void pencil_lines(const double* t, int n, const double* uh, const double* vh,
                  const double* shift, const double* span, double* c, double* degrees) {
  HWY_DYNAMIC_DISPATCH(PencilLines)(t, n, uh, vh, shift, span, c, degrees);
}

void row_lines(const double* row, int n, const double* x, const double* shift, const double* span,
               double* c, double* degrees) {
  HWY_DYNAMIC_DISPATCH(PencilRowLines)(row, n, x, shift, span, c, degrees);
}

void pencil_locate(const PencilFrame& frame, const PencilQueries& queries, PencilLocated& out) {
  HWY_DYNAMIC_DISPATCH(PencilLocate)(frame, queries, out);
}

}  // namespace zs
#endif  // HWY_ONCE
