// The batched gradient interpreter on Google Highway: one pass over the tape, each slot a
// Dual<double,3> for N lanes stored as four rows (value, ∂x, ∂y, ∂z) of N doubles, each row
// N/L vectors (L = 8 on AVX-512: one register a row at N = 8). Compiled once per target by
// hwy/foreach_target.h and dispatched at run time, as expr/batch_eval.cpp.
//
// Accuracy against the scalar TapeProgram::eval<Dual<double,3>> (tests/expr/
// batch_gradient_test.cpp checks it on random, NaN, ±inf, ±0 and subnormal lanes):
//   - exact (bit for bit in the value and all three partials): the arithmetic, POW_INT, SQRT,
//     ABS, SIGN, FLOOR, MIN, MAX, MOD, LENGTH2/3, CLAMP, SMIN — each the expression of
//     math/dual.h term by term (operator*= computes d·b.v + v·b.d, chain() keeps a zero
//     derivative zero, …), without FMA: d·b.v + v·b.d and d − q·b.d cancel in the partials of
//     real fields, where a fused product would move the result by more than an ulp of it; and
//     POW, ATAN2, which run the scalar Dual code lane by lane (no vector pow or atan2 in Highway
//     1.0.3).
//   - SIN, COS, TAN, ASIN, ACOS, ATAN, EXP, LOG: the value and the slope from Highway's vector
//     math (hwy/contrib/math) in the ranges of expr/batch_eval.cpp, each within the ulp stated
//     there, and the partials a.d·slope; outside those ranges the scalar Dual code lane by lane,
//     so NaN and ±inf lanes are exactly the scalar's.
#include "expr/batch_gradient.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS HWY_SSSE3  // as expr/batch_eval.cpp
#endif

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "expr/batch_gradient.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "hwy/contrib/math/math-inl.h"
#include "hwy/highway.h"
#include "expr/batch_simd-inl.h"

HWY_BEFORE_NAMESPACE();
namespace zs::expr {
namespace HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;
using D = Dual<double, 3>;

// Small tapes keep their slots on the stack: 32 KiB is 128 slots of 8 lanes, 256 of 4.
constexpr size_t stack_bytes = 32768;

/// One register's worth of lanes of a Dual<double,3>.
template <class V>
struct DV {
  V v, d[3];
};

template <int N, class Tag, class V = hn::Vec<Tag>>
HWY_INLINE DV<V> load(Tag t, const double* slot, int l) {
  DV<V> r;
  r.v = hn::LoadU(t, slot + l);
  for (int j = 0; j < 3; ++j) r.d[j] = hn::LoadU(t, slot + (j + 1) * N + l);
  return r;
}
template <int N, class Tag, class V>
HWY_INLINE void store(Tag t, double* slot, int l, const DV<V>& r) {
  hn::StoreU(r.v, t, slot + l);
  for (int j = 0; j < 3; ++j) hn::StoreU(r.d[j], t, slot + (j + 1) * N + l);
}

template <int N>
HWY_INLINE D lane(const double* slot, int l) {
  D r;
  r.v = slot[l];
  for (int j = 0; j < 3; ++j) r.d[j] = slot[(j + 1) * N + l];
  return r;
}
template <int N>
HWY_INLINE void set_lane(double* slot, int l, const D& r) {
  slot[l] = r.v;
  for (int j = 0; j < 3; ++j) slot[(j + 1) * N + l] = r.d[j];
}

/// zs::sign: x > 0 ? 1 : (x < 0 ? −1 : x).
template <class Tag, class V>
HWY_INLINE V vsign(Tag t, V x) {
  const V zero = hn::Zero(t), one = hn::Set(t, 1.0);
  return hn::IfThenElse(x > zero, one, hn::IfThenElse(x < zero, hn::Neg(one), x));
}
/// zs::ipow on a scalar (n ≥ 0): the same squaring schedule in every lane.
template <class Tag, class V>
HWY_INLINE V vipow(Tag t, V x, int n) {
  return n == 0 ? hn::Set(t, 1.0) : ipow_schedule(x, static_cast<unsigned>(n));
}

// ---- the Dual operations of math/dual.h, expression for expression ----

template <class Tag, class V>
HWY_INLINE DV<V> constant(Tag t, V c) {
  return {c, {hn::Zero(t), hn::Zero(t), hn::Zero(t)}};
}
template <class V>
HWY_INLINE DV<V> add(const DV<V>& a, const DV<V>& b) {
  DV<V> r;
  r.v = a.v + b.v;
  for (int i = 0; i < 3; ++i) r.d[i] = a.d[i] + b.d[i];
  return r;
}
template <class V>
HWY_INLINE DV<V> sub(const DV<V>& a, const DV<V>& b) {
  DV<V> r;
  r.v = a.v - b.v;
  for (int i = 0; i < 3; ++i) r.d[i] = a.d[i] - b.d[i];
  return r;
}
/// operator*=: d = d·b.v + v·b.d, then v·b.v.
template <class V>
HWY_INLINE DV<V> mul(const DV<V>& a, const DV<V>& b) {
  DV<V> r;
  for (int i = 0; i < 3; ++i) r.d[i] = a.d[i] * b.v + a.v * b.d[i];
  r.v = a.v * b.v;
  return r;
}
/// operator/=: q = v/b.v, inv = 1/b.v, d = (d − q·b.d)·inv.
template <class Tag, class V>
HWY_INLINE DV<V> div(Tag t, const DV<V>& a, const DV<V>& b) {
  DV<V> r;
  const V q = a.v / b.v;
  const V inv = hn::Set(t, 1.0) / b.v;
  for (int i = 0; i < 3; ++i) r.d[i] = (a.d[i] - q * b.d[i]) * inv;
  r.v = q;
  return r;
}
/// dual_detail::chain: a zero derivative stays zero whatever the slope.
template <class Tag, class V>
HWY_INLINE DV<V> chain(Tag t, const DV<V>& a, V value, V slope) {
  DV<V> r;
  r.v = value;
  const V zero = hn::Zero(t);
  for (int i = 0; i < 3; ++i) r.d[i] = hn::IfThenElse(a.d[i] == zero, zero, a.d[i] * slope);
  return r;
}
template <class V>
HWY_INLINE DV<V> chain_finite(const DV<V>& a, V value, V slope) {
  DV<V> r;
  r.v = value;
  for (int i = 0; i < 3; ++i) r.d[i] = a.d[i] * slope;
  return r;
}
/// Whole Duals: `yes` in the lanes where lhs < rhs, `no` elsewhere (NaN compares false).
template <class V>
HWY_INLINE DV<V> pick(const DV<V>& yes, const DV<V>& no, V lhs, V rhs) {
  DV<V> r;
  const auto m = lhs < rhs;
  r.v = hn::IfThenElse(m, yes.v, no.v);
  for (int i = 0; i < 3; ++i) r.d[i] = hn::IfThenElse(m, yes.d[i], no.d[i]);
  return r;
}
/// zs::min: b.v < a.v ? b : a.
template <class V>
HWY_INLINE DV<V> dmin(const DV<V>& a, const DV<V>& b) {
  return pick(b, a, b.v, a.v);
}
/// zs::max: a.v < b.v ? b : a.
template <class V>
HWY_INLINE DV<V> dmax(const DV<V>& a, const DV<V>& b) {
  return pick(b, a, a.v, b.v);
}
template <class Tag, class V>
HWY_INLINE DV<V> dsqrt(Tag t, const DV<V>& a) {
  const V s = hn::Sqrt(a.v);
  return chain(t, a, s, hn::Set(t, 0.5) / s);
}
template <class Tag, class V>
HWY_INLINE DV<V> dabs(Tag t, const DV<V>& a) {
  return chain_finite(a, hn::Abs(a.v), vsign(t, a.v));
}
/// op_POW_INT: a·a for k = 2, else ipow(Dual, n) (1/ipow(a, −n) below zero).
template <class Tag, class V>
HWY_INLINE DV<V> dpow_int(Tag t, const DV<V>& a, double k) {
  if (k == 2) return mul(a, a);
  const int n = static_cast<int>(k);
  if (n == 0) return constant(t, hn::Set(t, 1.0));
  const int m = n < 0 ? -n : n;
  const V below = vipow(t, a.v, m - 1);
  const DV<V> p = chain_finite(a, below * a.v, hn::Set(t, static_cast<double>(m)) * below);
  if (n > 0) return p;
  // operator/(T, Dual): q = 1/b.v, k = −q/b.v, d = k·b.d.
  DV<V> r;
  const V q = hn::Set(t, 1.0) / p.v;
  const V slope = hn::Neg(q) / p.v;
  r.v = q;
  for (int i = 0; i < 3; ++i) r.d[i] = slope * p.d[i];
  return r;
}
/// op_SMIN for every lane both ways, selected on k.v > 0 (the scalar's branch).
template <class Tag, class V>
HWY_INLINE DV<V> dsmin(Tag t, const DV<V>& a, const DV<V>& b, const DV<V>& k) {
  const DV<V> m = dmin(a, b);
  const DV<V> h = div(t, dmax(sub(k, dabs(t, sub(a, b))), constant(t, hn::Zero(t))), k);
  const DV<V> blended = sub(m, mul(mul(mul(h, h), k), constant(t, hn::Set(t, 0.25))));
  const auto positive = k.v > hn::Zero(t);
  DV<V> r;
  r.v = hn::IfThenElse(positive, blended.v, m.v);
  for (int i = 0; i < 3; ++i) r.d[i] = hn::IfThenElse(positive, blended.d[i], m.d[i]);
  return r;
}
/// zs::mod(Dual, Dual): q = floor(a/b), a − b·q in the value and a.d − b.d·q in the partials.
template <class Tag, class V>
HWY_INLINE DV<V> dmod(Tag, const DV<V>& a, const DV<V>& b) {
  const V q = vfloor(a.v / b.v);
  DV<V> r;
  r.v = a.v - b.v * q;
  for (int i = 0; i < 3; ++i) r.d[i] = a.d[i] - b.d[i] * q;
  return r;
}

/// The transcendental ops with a vector body (value and slope from hwy/contrib/math), and the
/// arguments it is used for (the rest run the scalar Dual code): expr/batch_eval.cpp's ranges.
constexpr bool vector_math(Op o) {
  return o == Op::SIN || o == Op::COS || o == Op::TAN || o == Op::ASIN || o == Op::ACOS ||
         o == Op::ATAN || o == Op::EXP || o == Op::LOG;
}

template <Op op, class Tag, class V>
HWY_INLINE auto math_in_range(Tag t, V a) {
  const V abs = hn::Abs(a);
  const V tiny = hn::Set(t, std::numeric_limits<double>::min());
  if constexpr (op == Op::SIN || op == Op::COS || op == Op::TAN) {
    return hn::And(abs <= hn::Set(t, 39000.0), abs >= tiny);
  } else if constexpr (op == Op::ASIN || op == Op::ACOS) {
    // Also short of ±1, where the slope 1/√(1 − x²) is infinite (the scalar code keeps it).
    return hn::And(abs < hn::Set(t, 1.0), abs >= tiny);
  } else if constexpr (op == Op::ATAN) {
    return hn::And(abs <= hn::Set(t, std::numeric_limits<double>::max()), abs >= tiny);
  } else if constexpr (op == Op::EXP) {
    return hn::And(a >= hn::Set(t, -708.0), a <= hn::Set(t, 706.0));
  } else {
    static_assert(op == Op::LOG);
    return hn::And(a >= tiny, a <= hn::Set(t, std::numeric_limits<double>::max()));
  }
}

template <Op op>
HWY_INLINE bool math_in_range_lane(double a) {
  const double abs = std::abs(a), tiny = std::numeric_limits<double>::min();
  if constexpr (op == Op::SIN || op == Op::COS || op == Op::TAN) return abs <= 39000 && abs >= tiny;
  if constexpr (op == Op::ASIN || op == Op::ACOS) return abs < 1 && abs >= tiny;
  if constexpr (op == Op::ATAN) return abs <= std::numeric_limits<double>::max() && abs >= tiny;
  if constexpr (op == Op::EXP) return a >= -708 && a <= 706;
  if constexpr (op == Op::LOG) return a >= tiny && a <= std::numeric_limits<double>::max();
}

template <Op op, class Tag, class V>
HWY_INLINE DV<V> math_op(Tag t, const DV<V>& a) {
  const V one = hn::Set(t, 1.0);
  if constexpr (op == Op::SIN) {
    return chain_finite(a, hn::Sin(t, a.v), hn::Cos(t, a.v));
  } else if constexpr (op == Op::COS) {
    return chain_finite(a, hn::Cos(t, a.v), hn::Neg(hn::Sin(t, a.v)));
  } else if constexpr (op == Op::TAN) {
    const V tan = hn::Sin(t, a.v) / hn::Cos(t, a.v);
    return chain_finite(a, tan, one + tan * tan);
  } else if constexpr (op == Op::ASIN) {
    return chain(t, a, hn::Asin(t, a.v), one / hn::Sqrt(one - a.v * a.v));
  } else if constexpr (op == Op::ACOS) {
    return chain(t, a, hn::Acos(t, a.v), hn::Neg(one) / hn::Sqrt(one - a.v * a.v));
  } else if constexpr (op == Op::ATAN) {
    return chain_finite(a, hn::Atan(t, a.v), one / (one + a.v * a.v));
  } else if constexpr (op == Op::EXP) {
    const V e = hn::Exp(t, a.v);
    return chain_finite(a, e, e);
  } else {
    static_assert(op == Op::LOG);
    return chain(t, a, hn::Log(t, a.v), one / a.v);
  }
}

/// Whether an op has a vector body (vector_op or math_op); the rest run lane by lane.
constexpr bool vectorised(Op op) { return op == Op::POW_INT || exact_vector_op(op); }

template <Op op, class Tag, class V>
HWY_INLINE DV<V> vector_op(Tag t, const DV<V>& a, const DV<V>& b, const DV<V>& c, double k) {
  if constexpr (op == Op::NEG) {
    DV<V> r;
    r.v = hn::Neg(a.v);
    for (int i = 0; i < 3; ++i) r.d[i] = hn::Neg(a.d[i]);
    return r;
  } else if constexpr (op == Op::ADD) {
    return add(a, b);
  } else if constexpr (op == Op::SUB) {
    return sub(a, b);
  } else if constexpr (op == Op::MUL) {
    return mul(a, b);
  } else if constexpr (op == Op::DIV) {
    return div(t, a, b);
  } else if constexpr (op == Op::POW_INT) {
    return dpow_int(t, a, k);
  } else if constexpr (op == Op::SQRT) {
    return dsqrt(t, a);
  } else if constexpr (op == Op::ABS) {
    return dabs(t, a);
  } else if constexpr (op == Op::SIGN) {
    return constant(t, vsign(t, a.v));
  } else if constexpr (op == Op::FLOOR) {
    return constant(t, vfloor(a.v));
  } else if constexpr (op == Op::MIN) {
    return dmin(a, b);
  } else if constexpr (op == Op::MAX) {
    return dmax(a, b);
  } else if constexpr (op == Op::MOD) {
    return dmod(t, a, b);
  } else if constexpr (op == Op::LENGTH2) {
    return dsqrt(t, add(mul(a, a), mul(b, b)));
  } else if constexpr (op == Op::LENGTH3) {
    return dsqrt(t, add(add(mul(a, a), mul(b, b)), mul(c, c)));
  } else if constexpr (op == Op::CLAMP) {
    return dmin(dmax(a, b), c);
  } else {
    static_assert(op == Op::SMIN);
    return dsmin(t, a, b, c);
  }
}

template <int N, Op op>
HWY_INLINE void scalar_lanes(double* r, const double* a, const double* b, const double* c,
                             double k) {
  for (int l = 0; l < N; ++l)
    set_lane<N>(r, l, apply<D>(op, lane<N>(a, l), lane<N>(b, l), lane<N>(c, l), k));
}

template <int N>
HWY_INLINE void run(const Instruction* code, size_t n, uint32_t result, double* s,
                    const double* x, const double* y, const double* z, D* out) {
  using Tag = hn::CappedTag<double, N>;
  const Tag t;
  constexpr int L = static_cast<int>(hn::MaxLanes(Tag()));
  static_assert(N % L == 0);
  constexpr int stride = 4 * N;  // doubles per slot
  const double* in[3] = {x, y, z};
  for (int var = 0; var < 3; ++var) {
    double* slot = s + var * stride;
    for (int l = 0; l < N; ++l) {
      slot[l] = in[var][l];  // Dual::variable(p, var): derivative 1 along var, 0 elsewhere
      for (int j = 0; j < 3; ++j) slot[(j + 1) * N + l] = j == var ? 1.0 : 0.0;
    }
  }
  for (size_t i = 3; i < n; ++i) {
    const Instruction& ins = code[i];
    double* r = s + i * stride;
    const double* a = s + size_t{ins.a} * stride;
    const double* b = s + size_t{ins.b} * stride;
    const double* c = s + size_t{ins.c} * stride;
    switch (ins.op) {
#define ZS_GRAD_V(ID) \
  case Op::ID:        \
    break;  // only in slots 0..2, filled above
#define ZS_GRAD_K(ID)                                                                 \
  case Op::ID: {                                                                      \
    static_assert(Op::ID == Op::CONST); /* op_CONST<Dual>(k) is (k; 0, 0, 0) */        \
    for (int l = 0; l < N; l += L) store<N>(t, r, l, constant(t, hn::Set(t, ins.k))); \
  } break;
#define ZS_GRAD_ANY(ID)                                                                    \
  case Op::ID:                                                                             \
    if constexpr (vectorised(Op::ID)) {                                                    \
      for (int l = 0; l < N; l += L)                                                       \
        store<N>(t, r, l,                                                                  \
                 vector_op<Op::ID>(t, load<N>(t, a, l), load<N>(t, b, l), load<N>(t, c, l), \
                                   ins.k));                                                \
    } else if constexpr (vector_math(Op::ID)) {                                            \
      bool all = true;                                                                     \
      for (int l = 0; l < N; l += L) {                                                     \
        const auto va = load<N>(t, a, l);                                                  \
        store<N>(t, r, l, math_op<Op::ID>(t, va));                                         \
        all = all && hn::AllTrue(t, math_in_range<Op::ID>(t, va.v));                       \
      }                                                                                    \
      if (HWY_UNLIKELY(!all))                                                              \
        for (int l = 0; l < N; ++l)                                                        \
          if (!math_in_range_lane<Op::ID>(a[l]))                                           \
            set_lane<N>(r, l, apply<D>(Op::ID, lane<N>(a, l), lane<N>(a, l), lane<N>(a, l), 0.0)); \
    } else {                                                                               \
      scalar_lanes<N, Op::ID>(r, a, b, c, ins.k);                                          \
    }                                                                                      \
    break;
#define ZS_GRAD_A(ID) ZS_GRAD_ANY(ID)
#define ZS_GRAD_AK(ID) ZS_GRAD_ANY(ID)
#define ZS_GRAD_AB(ID) ZS_GRAD_ANY(ID)
#define ZS_GRAD_ABC(ID) ZS_GRAD_ANY(ID)
#define ZS_GRAD(ID, OPERANDS, ...) ZS_GRAD_##OPERANDS(ID)
      ZS_OPCODES(ZS_GRAD)
#undef ZS_GRAD
#undef ZS_GRAD_V
#undef ZS_GRAD_K
#undef ZS_GRAD_ANY
#undef ZS_GRAD_A
#undef ZS_GRAD_AK
#undef ZS_GRAD_AB
#undef ZS_GRAD_ABC
    }
  }
  const double* f = s + size_t{result} * stride;
  for (int l = 0; l < N; ++l) out[l] = lane<N>(f, l);
}

template <int N>
HWY_INLINE void run_buffered(const TapeProgram& program, const double* x, const double* y,
                             const double* z, D* out) {
  const size_t n = program.code().size();
  constexpr size_t stack_slots = stack_bytes / (sizeof(double) * 4 * N);
  if (n <= stack_slots) {
    alignas(64) double slots[stack_slots * 4 * N];
    run<N>(program.code().data(), n, program.result(), slots, x, y, z, out);
    return;
  }
  // Large tapes: one growing buffer per thread and width, so steady state never allocates.
  thread_local std::vector<double> scratch;
  if (scratch.size() < n * 4 * N) scratch.resize(n * 4 * N);
  run<N>(program.code().data(), n, program.result(), scratch.data(), x, y, z, out);
}

}  // namespace

void Gradient4(const TapeProgram& program, const double* x, const double* y, const double* z,
               D* out) {
  run_buffered<4>(program, x, y, z, out);
}
void Gradient8(const TapeProgram& program, const double* x, const double* y, const double* z,
               D* out) {
  run_buffered<8>(program, x, y, z, out);
}

}  // namespace HWY_NAMESPACE
}  // namespace zs::expr
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace zs::expr {

HWY_EXPORT(Gradient4);
HWY_EXPORT(Gradient8);

namespace {

using D = Dual<double, 3>;
using GradientFn = void (*)(const TapeProgram&, const double*, const double*, const double*, D*);

/// The compiled 4- and 8-lane code of `isa` (expr/batch_eval.cpp has already chosen an isa
/// this CPU runs and this build has, so every case below exists when it is asked for).
std::pair<GradientFn, GradientFn> entries(BatchIsa isa) {
  switch (isa) {
#if HWY_TARGETS & HWY_AVX3
    case BatchIsa::avx3: return {&N_AVX3::Gradient4, &N_AVX3::Gradient8};
#endif
#if HWY_TARGETS & HWY_AVX2
    case BatchIsa::avx2: return {&N_AVX2::Gradient4, &N_AVX2::Gradient8};
#endif
#if HWY_TARGETS & HWY_SSE4
    case BatchIsa::sse4: return {&N_SSE4::Gradient4, &N_SSE4::Gradient8};
#endif
#if HWY_TARGETS & HWY_SCALAR
    default: return {&N_SCALAR::Gradient4, &N_SCALAR::Gradient8};
#else
    // Builds without the scalar target (clang 14 with sanitizers: the fuzz preset) never ask
    // for it: batch_eval only chooses an isa this build has.
    default: return {nullptr, nullptr};
#endif
  }
}

}  // namespace

template <int N>
void eval_batch_gradient(BatchIsa isa, const TapeProgram& program, const double* x,
                         const double* y, const double* z, D* out) {
  // The best compiled target this CPU runs at or below `isa`.
  static const std::vector<BatchIsa> isas = batch_isas();
  BatchIsa use = BatchIsa::scalar;
  for (BatchIsa candidate : isas)
    if (static_cast<int>(candidate) <= static_cast<int>(isa)) use = candidate;
  const auto [four, eight] = entries(use);
  (N == 4 ? four : eight)(program, x, y, z, out);
}

template <int N>
void eval_batch_gradient(const TapeProgram& program, const double* x, const double* y,
                         const double* z, D* out) {
  if constexpr (N == 4)
    HWY_DYNAMIC_DISPATCH(Gradient4)(program, x, y, z, out);
  else
    HWY_DYNAMIC_DISPATCH(Gradient8)(program, x, y, z, out);
}

template <int N>
void eval_batch_gradient(const Tape& tape, const double* x, const double* y, const double* z,
                         D* out) {
  if (tape.empty()) {
    for (int l = 0; l < N; ++l) out[l] = D(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  eval_batch_gradient<N>(tape.program(), x, y, z, out);
}

#define ZS_INSTANTIATE(N)                                                                    \
  template void eval_batch_gradient<N>(BatchIsa, const TapeProgram&, const double*,         \
                                       const double*, const double*, D*);                   \
  template void eval_batch_gradient<N>(const TapeProgram&, const double*, const double*,    \
                                       const double*, D*);                                  \
  template void eval_batch_gradient<N>(const Tape&, const double*, const double*,           \
                                       const double*, D*);
ZS_INSTANTIATE(4)
ZS_INSTANTIATE(8)
#undef ZS_INSTANTIATE

}  // namespace zs::expr
#endif  // HWY_ONCE
