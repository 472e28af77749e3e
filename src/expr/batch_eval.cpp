// The batched interpreter on Google Highway: one pass over the tape, each instruction applied to
// N lanes as N/L vectors of L lanes (L = 16 floats or 8 doubles on AVX-512, half that on AVX2, a
// quarter on SSE4, one lane on HWY_SCALAR; hn::CappedTag keeps a vector within N). This file is compiled once
// per target by hwy/foreach_target.h, and eval_batch calls the best one through
// HWY_DYNAMIC_DISPATCH, so the binary stays plain x86-64 and still runs AVX-512 where it can.
//
// Accuracy against the scalar interpreter TapeProgram::eval<T> (tests/expr/batch_eval_test.cpp
// states and checks these bounds on random, NaN, ±inf, ±0 and subnormal lanes):
//   - exact (bit for bit, −0 included): CONST, NEG, ADD, SUB, MUL, DIV, POW_INT (the same
//     squaring schedule as ipow), SQRT, ABS, SIGN, FLOOR, MIN, MAX, MOD, CLAMP, SMIN (the same
//     operation order as op_SMIN, no FMA), and POW, ATAN2, which still call libm lane by lane
//     (Highway 1.0.3 has no vector pow or atan2, and exp(b·log a) measured 35 ulp in double and
//     73 in float on a^2.5, a in [1e-10, 1e10]).
//   - LENGTH2, LENGTH3: the sum of squares by FMA, within 1 ulp of the scalar's (measured max
//     1 ulp).
//   - SIN, COS, TAN (|x| ≤ 39000; tan as sin/cos), ASIN, ACOS (|x| ≤ 1), ATAN, EXP (a normal
//     result), LOG (a normal argument): Highway's hwy/contrib/math, within the ulp stated at each
//     in math_fast against long double; outside those ranges, and for NaN, ±inf, ±0 and
//     subnormal arguments, libm lane by lane, so special values come out exactly where the
//     scalar interpreter has them.
//   - a SIN and a COS of the same operand in double (TapeProgram::sincos_partners, as in the
//     gyroid): both from one reduction (sin_cos_fast), within 2 ulp, in the same ranges.
#include "expr/batch_eval.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

// SSSE3 would only add a fifth copy of the code between HWY_SCALAR and SSE4.
#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS HWY_SSSE3
#endif

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "expr/batch_eval.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep

#include "hwy/contrib/math/math-inl.h"
#include "hwy/highway.h"
#include "expr/batch_simd-inl.h"
#include "expr/sin_cos-inl.h"

HWY_BEFORE_NAMESPACE();
namespace zs::expr {
namespace HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;

// Small tapes keep their slots on the stack: 16 KiB is 128 slots of 16 doubles, 256 of 8.
constexpr size_t stack_bytes = 16384;

template <class T, int N>
struct Lanes {
  using D = hn::CappedTag<T, N>;
  using V = hn::Vec<D>;
  static constexpr int L = static_cast<int>(hn::MaxLanes(D()));
  static_assert(N % L == 0);
};

/// zs::min: b < a ? b : a (a on ties and when either is NaN and b < a fails).
template <class V>
HWY_INLINE V vmin(V a, V b) {
  return hn::IfThenElse(b < a, b, a);
}
/// zs::max: a < b ? b : a.
template <class V>
HWY_INLINE V vmax(V a, V b) {
  return hn::IfThenElse(a < b, b, a);
}

/// One op's vector body: the lanes of one register.
template <Op op, class D, class V = hn::Vec<D>>
HWY_INLINE V vector_op(D d, V a, V b, V c) {
  using T = hn::TFromD<D>;
  const V zero = hn::Zero(d);
  if constexpr (op == Op::NEG) {
    return hn::Neg(a);
  } else if constexpr (op == Op::ADD) {
    return a + b;
  } else if constexpr (op == Op::SUB) {
    return a - b;
  } else if constexpr (op == Op::MUL) {
    return a * b;
  } else if constexpr (op == Op::DIV) {
    return a / b;
  } else if constexpr (op == Op::SQRT) {
    return hn::Sqrt(a);
  } else if constexpr (op == Op::ABS) {
    return hn::Abs(a);  // the sign bit cleared, as fabs
  } else if constexpr (op == Op::SIGN) {
    // zs::sign: x > 0 ? 1 : (x < 0 ? −1 : x).
    const V one = hn::Set(d, T(1));
    return hn::IfThenElse(a > zero, one, hn::IfThenElse(a < zero, hn::Neg(one), a));
  } else if constexpr (op == Op::FLOOR) {
    return vfloor(a);
  } else if constexpr (op == Op::MIN) {
    return vmin(a, b);
  } else if constexpr (op == Op::MAX) {
    return vmax(a, b);
  } else if constexpr (op == Op::MOD) {
    // zs::mod: a − b·floor(a/b), rounded as the scalar (no FMA: the sign of a result near 0
    // would change).
    return a - b * vfloor(a / b);
  } else if constexpr (op == Op::LENGTH2) {
    return hn::Sqrt(hn::MulAdd(a, a, b * b));
  } else if constexpr (op == Op::LENGTH3) {
    return hn::Sqrt(hn::MulAdd(c, c, hn::MulAdd(b, b, a * a)));
  } else if constexpr (op == Op::CLAMP) {
    return vmin(vmax(a, b), c);
  } else {
    static_assert(op == Op::SMIN);
    // op_SMIN with k = c: both sides in every lane, k > 0 selects (the unused side may be NaN
    // or inf, which traps nothing).
    const V m = vmin(a, b);
    const V h = vmax(c - hn::Abs(a - b), zero) / c;
    const V blended = m - h * h * c * hn::Set(d, T(0.25));
    return hn::IfThenElse(c > zero, blended, m);
  }
}

/// The ops vector_op has a body for.
constexpr bool vectorised(Op op) { return exact_vector_op(op); }

/// Highway's vector transcendental for `op` where it is accurate (`in_range`, a mask), libm's
/// elsewhere. The ranges also send NaN, ±inf and ±0 to libm, so every special value (and the
/// sign of a zero result) is the scalar's.
constexpr bool vector_math(Op o) {
  return o == Op::SIN || o == Op::COS || o == Op::TAN || o == Op::ASIN || o == Op::ACOS || o == Op::ATAN ||
         o == Op::EXP || o == Op::LOG;
}

template <Op op, class D, class V = hn::Vec<D>>
HWY_INLINE V math_fast(D d, V a) {
  // The max error against long double (in ulp of T) measured on 10⁶ arguments per op over its
  // range, uniform and log-uniform, on AVX3 and SSE4 (double / float); the bound after it is
  // what tests/expr/batch_eval_test.cpp (VectorMathIsWithinItsStatedUlp) holds each target to.
  if constexpr (op == Op::SIN) return hn::Sin(d, a);  // 2.57 / 2.32 → 3
  else if constexpr (op == Op::COS) return hn::Cos(d, a);  // 2.87 / 2.29 → 3
  else if constexpr (op == Op::TAN) return hn::Sin(d, a) / hn::Cos(d, a);  // 3.77 / 4.03 → 5
  else if constexpr (op == Op::ASIN) return hn::Asin(d, a);  // 2.35 / 2.41 → 3
  else if constexpr (op == Op::ACOS) return hn::Acos(d, a);  // 1.19 / 1.26 → 2
  else if constexpr (op == Op::ATAN) return hn::Atan(d, a);  // 1.94 / 2.48 → 3
  else if constexpr (op == Op::EXP) return hn::Exp(d, a);  // 1.01 / 0.98 → 2
  else {
    static_assert(op == Op::LOG);
    return hn::Log(d, a);  // 0.94 / 0.92 → 2
  }
}

/// The arguments math_fast takes: the rest (and NaN, ±inf, ±0) go to libm.
template <Op op, class D, class V = hn::Vec<D>>
HWY_INLINE auto math_in_range(D d, V a) {
  using T = hn::TFromD<D>;
  constexpr bool is_double = sizeof(T) == 8;
  const V abs = hn::Abs(a);
  const V tiny = hn::Set(d, std::numeric_limits<T>::min());
  if constexpr (op == Op::SIN || op == Op::COS || op == Op::TAN) {
    return hn::And(abs <= hn::Set(d, T(39000)), abs >= tiny);
  } else if constexpr (op == Op::ASIN || op == Op::ACOS) {
    return hn::And(abs <= hn::Set(d, T(1)), abs >= tiny);
  } else if constexpr (op == Op::ATAN) {
    return hn::And(abs <= hn::Set(d, std::numeric_limits<T>::max()), abs >= tiny);
  } else if constexpr (op == Op::EXP) {
    // e^x normal: x in [−708, 706] (double), [−87, 88] (float).
    return hn::And(a >= hn::Set(d, is_double ? T(-708) : T(-87)),
                   a <= hn::Set(d, is_double ? T(706) : T(88)));
  } else {
    static_assert(op == Op::LOG);
    return hn::And(a >= tiny, a <= hn::Set(d, std::numeric_limits<T>::max()));
  }
}

template <Op op, class T>
HWY_INLINE bool math_in_range_lane(T a) {
  constexpr bool is_double = sizeof(T) == 8;
  const T abs = std::abs(a), tiny = std::numeric_limits<T>::min();
  if constexpr (op == Op::SIN || op == Op::COS || op == Op::TAN) return abs <= T(39000) && abs >= tiny;
  if constexpr (op == Op::ASIN || op == Op::ACOS) return abs <= T(1) && abs >= tiny;
  if constexpr (op == Op::ATAN) return abs <= std::numeric_limits<T>::max() && abs >= tiny;
  if constexpr (op == Op::EXP)
    return a >= (is_double ? T(-708) : T(-87)) && a <= (is_double ? T(706) : T(88));
  if constexpr (op == Op::LOG) return a >= tiny && a <= std::numeric_limits<T>::max();
}

template <Op op, class T, int N>
HWY_INLINE void math_lanes(T* HWY_RESTRICT r, const T* HWY_RESTRICT a) {
  using Ln = Lanes<T, N>;
  const typename Ln::D d;
  bool all = true;
  for (int l = 0; l < N; l += Ln::L) {
    const auto v = hn::LoadU(d, a + l);
    hn::StoreU(math_fast<op>(d, v), d, r + l);
    all = all && hn::AllTrue(d, math_in_range<op>(d, v));
  }
  if (HWY_LIKELY(all)) return;
  for (int l = 0; l < N; ++l)
    if (!math_in_range_lane<op>(a[l])) r[l] = apply<T>(op, a[l], a[l], a[l], 0.0);
}

/// A paired SIN or COS at instruction i (`partner` its other half, or 0): at the earlier of the
/// two both slots are written, from sin_cos_fast (expr/sin_cos-inl.h) where math_in_range
/// holds and from libm lane by lane elsewhere (as math_lanes); the later one has nothing left
/// to do. False where the instruction is not paired (or T is float): math_lanes computes it.
template <Op op, class T, int N, int S>
HWY_INLINE bool paired_sin_cos(uint32_t partner, size_t i, T* HWY_RESTRICT s,
                               const T* HWY_RESTRICT a) {
  if constexpr (!std::is_same_v<T, double>) {
    return false;
  } else {
    if (partner == 0) return false;
    if (partner < i) return true;
    T* sin_slot = s + (op == Op::SIN ? i : partner) * S;
    T* cos_slot = s + (op == Op::SIN ? partner : i) * S;
    using Ln = Lanes<T, N>;
    const typename Ln::D d;
    bool all = true;
    for (int l = 0; l < N; l += Ln::L) {
      const auto v = hn::LoadU(d, a + l);
      hn::Vec<typename Ln::D> sin_v, cos_v;
      sin_cos_fast(d, v, sin_v, cos_v);
      hn::StoreU(sin_v, d, sin_slot + l);
      hn::StoreU(cos_v, d, cos_slot + l);
      all = all && hn::AllTrue(d, math_in_range<Op::SIN>(d, v));
    }
    if (HWY_LIKELY(all)) return true;
    for (int l = 0; l < N; ++l)
      if (!math_in_range_lane<Op::SIN>(a[l])) {
        sin_slot[l] = apply<T>(Op::SIN, a[l], a[l], a[l], 0.0);
        cos_slot[l] = apply<T>(Op::COS, a[l], a[l], a[l], 0.0);
      }
    return true;
  }
}

/// op_POW_INT on N lanes: the exponent is the same in every lane, so ipow's squaring schedule is
/// too, and runs as whole-vector multiplications in the order ipow (math/dual.h) does them.
template <class D, class V = hn::Vec<D>>
HWY_INLINE V pow_int(D d, V a, double k) {
  using T = hn::TFromD<D>;
  if (k == 2) return a * a;
  const int n = static_cast<int>(k);
  if (n == 0) return hn::Set(d, T(1));
  const V r = ipow_schedule(a, n < 0 ? 0u - static_cast<unsigned>(n) : static_cast<unsigned>(n));
  return n < 0 ? hn::Set(d, T(1)) / r : r;
}

/// Instructions 3 … n − 1 over slots whose x, y and z (slots 0, 1, 2) are filled; with
/// `constants` false the CONST slots are taken as already holding their values (BatchFrame).
/// The first N lanes of slots S lanes apart (a frame's lane count may exceed a block's).
/// `partner`: TapeProgram::sincos_partners.
template <class T, int N, bool constants, int S = N>
HWY_INLINE void run_code(const Instruction* code, size_t n, const uint32_t* partner,
                         T* HWY_RESTRICT s) {
  static_assert(N <= S);
  using Ln = Lanes<T, N>;
  const typename Ln::D d;
  constexpr int L = Ln::L;
  for (size_t i = 3; i < n; ++i) {
    const Instruction& in = code[i];
    T* r = s + i * S;
    const T* a = s + size_t{in.a} * S;
    const T* b = s + size_t{in.b} * S;
    const T* c = s + size_t{in.c} * S;
    switch (in.op) {
#define ZS_BATCH_V(ID) \
  case Op::ID:         \
    break;  // only in slots 0..2, filled above
#define ZS_BATCH_K(ID)                                                      \
  case Op::ID:                                                              \
    if constexpr (constants) {                                              \
      const auto value = hn::Set(d, op_##ID<T>(in.k));                      \
      for (int l = 0; l < N; l += L) hn::StoreU(value, d, r + l);           \
    }                                                                       \
    break;
#define ZS_BATCH_AK(ID)                                                     \
  case Op::ID:                                                              \
    if (in.k == 2) { /* the common square, decided once for all N lanes */  \
      for (int l = 0; l < N; l += L) {                                      \
        const auto v = hn::LoadU(d, a + l);                                 \
        hn::StoreU(v * v, d, r + l);                                        \
      }                                                                     \
    } else {                                                                \
      for (int l = 0; l < N; l += L)                                        \
        hn::StoreU(pow_int(d, hn::LoadU(d, a + l), in.k), d, r + l);        \
    }                                                                       \
    break;
#define ZS_BATCH_ANY(ID)                                                                  \
  case Op::ID:                                                                            \
    if constexpr (vectorised(Op::ID)) {                                                   \
      for (int l = 0; l < N; l += L)                                                      \
        hn::StoreU(vector_op<Op::ID>(d, hn::LoadU(d, a + l), hn::LoadU(d, b + l),         \
                                     hn::LoadU(d, c + l)),                                \
                   d, r + l);                                                             \
    } else if constexpr (vector_math(Op::ID)) {                                           \
      if constexpr (Op::ID == Op::SIN || Op::ID == Op::COS)                               \
        if (paired_sin_cos<Op::ID, T, N, S>(partner[i], i, s, a)) break;                  \
      math_lanes<Op::ID, T, N>(r, a);                                                     \
    } else {                                                                              \
      for (int l = 0; l < N; ++l) r[l] = apply<T>(Op::ID, a[l], b[l], c[l], in.k);        \
    }                                                                                     \
    break;
#define ZS_BATCH_A(ID) ZS_BATCH_ANY(ID)
#define ZS_BATCH_AB(ID) ZS_BATCH_ANY(ID)
#define ZS_BATCH_ABC(ID) ZS_BATCH_ANY(ID)
#define ZS_BATCH(ID, OPERANDS, ...) ZS_BATCH_##OPERANDS(ID)
      ZS_OPCODES(ZS_BATCH)
#undef ZS_BATCH
#undef ZS_BATCH_V
#undef ZS_BATCH_K
#undef ZS_BATCH_AK
#undef ZS_BATCH_ANY
#undef ZS_BATCH_A
#undef ZS_BATCH_AB
#undef ZS_BATCH_ABC
    }
  }
}

template <class T, int N>
HWY_INLINE void run(const Instruction* code, size_t n, const uint32_t* partner, uint32_t result,
                    T* HWY_RESTRICT s, const T* x, const T* y, const T* z, T* out) {
  using Ln = Lanes<T, N>;
  const typename Ln::D d;
  constexpr int L = Ln::L;
  for (int l = 0; l < N; l += L) {
    hn::StoreU(hn::LoadU(d, x + l), d, s + l);
    hn::StoreU(hn::LoadU(d, y + l), d, s + N + l);
    hn::StoreU(hn::LoadU(d, z + l), d, s + 2 * N + l);
  }
  run_code<T, N, true>(code, n, partner, s);
  const T* f = s + size_t{result} * N;
  for (int l = 0; l < N; l += L) hn::StoreU(hn::LoadU(d, f + l), d, out + l);
}

template <class T, int N>
HWY_INLINE void run_buffered(const TapeProgram& program, const T* x, const T* y, const T* z,
                             T* out) {
  const size_t n = program.code().size();
  constexpr size_t stack_slots = stack_bytes / (sizeof(T) * N);
  if (n <= stack_slots) {
    alignas(64) T slots[stack_slots * N];
    run<T, N>(program.code().data(), n, program.sincos_partners().data(), program.result(), slots,
              x, y, z, out);
    return;
  }
  // Large tapes: one growing buffer per thread, type and width, so steady state never allocates.
  thread_local std::vector<T> scratch;
  if (scratch.size() < n * N) scratch.resize(n * N);
  run<T, N>(program.code().data(), n, program.sincos_partners().data(), program.result(),
            scratch.data(), x, y, z, out);
}

}  // namespace

// The entry points of this target, one per (type, lanes): HWY_EXPORT takes plain function names.
#define ZS_ENTRY(NAME, T, N)                                                                     \
  void NAME(const TapeProgram& program, const T* x, const T* y, const T* z, T* out) {            \
    run_buffered<T, N>(program, x, y, z, out);                                                   \
  }
ZS_ENTRY(EvalF4, float, 4)
ZS_ENTRY(EvalF8, float, 8)
ZS_ENTRY(EvalF16, float, 16)
ZS_ENTRY(EvalF64, float, 64)
ZS_ENTRY(EvalD4, double, 4)
ZS_ENTRY(EvalD8, double, 8)
ZS_ENTRY(EvalD16, double, 16)
ZS_ENTRY(EvalD64, double, 64)
#undef ZS_ENTRY

/// The constants' slots of a BatchFrame, as run_code fills them.
template <class T, int N>
HWY_INLINE void fill_constants(const TapeProgram& program, T* HWY_RESTRICT s) {
  using Ln = Lanes<T, N>;
  const typename Ln::D d;
  const std::vector<Instruction>& code = program.code();
  for (size_t i = 3; i < code.size(); ++i) {
    if (code[i].op != Op::CONST) continue;
    const auto value = hn::Set(d, op_CONST<T>(code[i].k));
    for (int l = 0; l < N; l += Ln::L) hn::StoreU(value, d, s + i * N + l);
  }
}

// BatchFrame's: its constants, once; the tape over slots already holding x, y, z and them —
// the first 32, 64, 96 or 128 lanes of a frame of 64 or 128 (BatchFrame::run).
void FrameFillF64(const TapeProgram& program, float* slots) { fill_constants<float, 64>(program, slots); }
void FrameFillD64(const TapeProgram& program, double* slots) { fill_constants<double, 64>(program, slots); }
void FrameFillF128(const TapeProgram& program, float* slots) { fill_constants<float, 128>(program, slots); }
void FrameFillD128(const TapeProgram& program, double* slots) { fill_constants<double, 128>(program, slots); }
#define ZS_FRAME(NAME, T, N, S)                                                     \
  void NAME(const TapeProgram& program, T* slots) {                                 \
    run_code<T, N, false, S>(program.code().data(), program.code().size(),            \
                             program.sincos_partners().data(), slots);                 \
  }
ZS_FRAME(FrameF64x32, float, 32, 64)
ZS_FRAME(FrameF64, float, 64, 64)
ZS_FRAME(FrameD64x32, double, 32, 64)
ZS_FRAME(FrameD64, double, 64, 64)
ZS_FRAME(FrameF128x32, float, 32, 128)
ZS_FRAME(FrameF128x64, float, 64, 128)
ZS_FRAME(FrameF128x96, float, 96, 128)
ZS_FRAME(FrameF128, float, 128, 128)
ZS_FRAME(FrameD128x32, double, 32, 128)
ZS_FRAME(FrameD128x64, double, 64, 128)
ZS_FRAME(FrameD128x96, double, 96, 128)
ZS_FRAME(FrameD128, double, 128, 128)
#undef ZS_FRAME

}  // namespace HWY_NAMESPACE
}  // namespace zs::expr
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace zs::expr {

HWY_EXPORT(EvalF4);
HWY_EXPORT(EvalF8);
HWY_EXPORT(EvalF16);
HWY_EXPORT(EvalF64);
HWY_EXPORT(EvalD4);
HWY_EXPORT(EvalD8);
HWY_EXPORT(EvalD16);
HWY_EXPORT(EvalD64);
HWY_EXPORT(FrameF64x32);
HWY_EXPORT(FrameF64);
HWY_EXPORT(FrameD64x32);
HWY_EXPORT(FrameD64);
HWY_EXPORT(FrameFillF64);
HWY_EXPORT(FrameFillD64);
HWY_EXPORT(FrameF128x32);
HWY_EXPORT(FrameF128x64);
HWY_EXPORT(FrameF128x96);
HWY_EXPORT(FrameF128);
HWY_EXPORT(FrameD128x32);
HWY_EXPORT(FrameD128x64);
HWY_EXPORT(FrameD128x96);
HWY_EXPORT(FrameD128);
HWY_EXPORT(FrameFillF128);
HWY_EXPORT(FrameFillD128);

namespace {

template <class T>
using EvalFn = void (*)(const TapeProgram&, const T*, const T*, const T*, T*);

template <class T>
using FrameFn = void (*)(const TapeProgram&, T*);

/// Which of a frame of N lanes' runs serves a block of `lanes` (1 … N): its first 32, 64, 96 or
/// 128 lanes, the block rounded up to a multiple of 32.
template <int N>
int frame_quarter(int lanes) {
  return (std::clamp(lanes, 1, N) + 31) / 32 - 1;
}

struct Entries {
  EvalFn<float> f4, f8, f16, f64;
  EvalFn<double> d4, d8, d16, d64;
  /// A frame's runs over its first 32, 64, (96, 128) lanes.
  FrameFn<float> frame_f64[2], frame_f128[4];
  FrameFn<double> frame_d64[2], frame_d128[4];
  /// A frame of N lanes run over its first `lanes` (1 … N), rounded up to a multiple of 32.
  template <class T, int N>
  FrameFn<T> frame(int lanes) const {
    const int quarter = frame_quarter<N>(lanes);
    if constexpr (std::is_same_v<T, float>)
      return N == 64 ? frame_f64[quarter] : frame_f128[quarter];
    else
      return N == 64 ? frame_d64[quarter] : frame_d128[quarter];
  }
  template <class T, int N>
  EvalFn<T> get() const {
    if constexpr (std::is_same_v<T, float>)
      return N == 4 ? f4 : N == 8 ? f8 : N == 16 ? f16 : f64;
    else
      return N == 4 ? d4 : N == 8 ? d8 : N == 16 ? d16 : d64;
  }
};

#define ZS_ENTRIES(NS)                                                                         \
  Entries{&NS::EvalF4, &NS::EvalF8, &NS::EvalF16, &NS::EvalF64, &NS::EvalD4, &NS::EvalD8,       \
          &NS::EvalD16, &NS::EvalD64, {&NS::FrameF64x32, &NS::FrameF64},                          \
          {&NS::FrameF128x32, &NS::FrameF128x64, &NS::FrameF128x96, &NS::FrameF128},              \
          {&NS::FrameD64x32, &NS::FrameD64},                                                      \
          {&NS::FrameD128x32, &NS::FrameD128x64, &NS::FrameD128x96, &NS::FrameD128}}

/// The compiled code of `isa`, or null where this build has none.
const Entries* entries(BatchIsa isa) {
  switch (isa) {
#if HWY_TARGETS & HWY_AVX3
    case BatchIsa::avx3: {
      static const Entries e = ZS_ENTRIES(N_AVX3);
      return &e;
    }
#endif
#if HWY_TARGETS & HWY_AVX2
    case BatchIsa::avx2: {
      static const Entries e = ZS_ENTRIES(N_AVX2);
      return &e;
    }
#endif
#if HWY_TARGETS & HWY_SSE4
    case BatchIsa::sse4: {
      static const Entries e = ZS_ENTRIES(N_SSE4);
      return &e;
    }
#endif
#if HWY_TARGETS & HWY_SCALAR
    case BatchIsa::scalar: {
      static const Entries e = ZS_ENTRIES(N_SCALAR);
      return &e;
    }
#endif
    default:
      return nullptr;
  }
}
#undef ZS_ENTRIES

int64_t target_bit(BatchIsa isa) {
  switch (isa) {
    case BatchIsa::avx3: return HWY_AVX3;
    case BatchIsa::avx2: return HWY_AVX2;
    case BatchIsa::sse4: return HWY_SSE4;
    case BatchIsa::scalar: return HWY_SCALAR;
  }
  return 0;
}

/// Asked once: hwy::SupportedTargets runs CPUID, which a virtual machine traps (microseconds).
bool runs(BatchIsa isa) {
  static const int64_t supported = hwy::SupportedTargets();
  if (entries(isa) == nullptr) return false;
  return isa == BatchIsa::scalar || (supported & target_bit(isa)) != 0;
}

/// `isa` if this CPU runs it, else the best one below it that it does.
BatchIsa usable(BatchIsa isa) {
  while (isa != BatchIsa::scalar && !runs(isa)) isa = static_cast<BatchIsa>(static_cast<int>(isa) - 1);
  return isa;
}

}  // namespace

std::vector<BatchIsa> batch_isas() {
  static const std::vector<BatchIsa> all = [] {
    std::vector<BatchIsa> list;
    for (BatchIsa isa : {BatchIsa::scalar, BatchIsa::sse4, BatchIsa::avx2, BatchIsa::avx3})
      if (runs(isa)) list.push_back(isa);
    return list;
  }();
  return all;
}

BatchIsa best_batch_isa() {
  static const BatchIsa best = batch_isas().back();
  return best;
}

const char* to_string(BatchIsa isa) {
  switch (isa) {
    case BatchIsa::scalar: return "scalar";
    case BatchIsa::sse4: return "sse4";
    case BatchIsa::avx2: return "avx2";
    case BatchIsa::avx3: return "avx3";
  }
  return "?";
}

template <class T, int N>
void eval_batch(BatchIsa isa, const TapeProgram& program, const T* x, const T* y, const T* z,
                T* out) {
  entries(usable(isa))->get<T, N>()(program, x, y, z, out);
}

template <class T, int N>
void eval_batch(const TapeProgram& program, const T* x, const T* y, const T* z, T* out) {
  if constexpr (std::is_same_v<T, float>) {
    if constexpr (N == 4) HWY_DYNAMIC_DISPATCH(EvalF4)(program, x, y, z, out);
    if constexpr (N == 8) HWY_DYNAMIC_DISPATCH(EvalF8)(program, x, y, z, out);
    if constexpr (N == 16) HWY_DYNAMIC_DISPATCH(EvalF16)(program, x, y, z, out);
    if constexpr (N == 64) HWY_DYNAMIC_DISPATCH(EvalF64)(program, x, y, z, out);
  } else {
    if constexpr (N == 4) HWY_DYNAMIC_DISPATCH(EvalD4)(program, x, y, z, out);
    if constexpr (N == 8) HWY_DYNAMIC_DISPATCH(EvalD8)(program, x, y, z, out);
    if constexpr (N == 16) HWY_DYNAMIC_DISPATCH(EvalD16)(program, x, y, z, out);
    if constexpr (N == 64) HWY_DYNAMIC_DISPATCH(EvalD64)(program, x, y, z, out);
  }
}

template <class T, int N>
void eval_batch(const Tape& tape, const T* x, const T* y, const T* z, T* out) {
  if (tape.empty()) {
    for (int l = 0; l < N; ++l) out[l] = std::numeric_limits<T>::quiet_NaN();
    return;
  }
  eval_batch<T, N>(tape.program(), x, y, z, out);
}

template <class T, int N>
BatchFrame<T, N>::BatchFrame(const TapeProgram& program) : program_(&program), slots_(inline_) {
  bind(program);
}

template <class T, int N>
void BatchFrame<T, N>::bind(const TapeProgram& program) {
  program_ = &program;
  if (bound_ == program.id()) return;
  const std::vector<Instruction>& code = program.code();
  if (code.size() <= inline_slots) {
    slots_ = inline_;
  } else {
    if (code.size() > heap_slots_) {
      heap_ = std::make_unique_for_overwrite<T[]>(code.size() * N);
      heap_slots_ = code.size();
    }
    slots_ = heap_.get();
  }
  static_assert(N == 64 || N == 128);
  if constexpr (std::is_same_v<T, float>)
    (N == 64 ? HWY_DYNAMIC_DISPATCH(FrameFillF64) : HWY_DYNAMIC_DISPATCH(FrameFillF128))(program, slots_);
  else
    (N == 64 ? HWY_DYNAMIC_DISPATCH(FrameFillD64) : HWY_DYNAMIC_DISPATCH(FrameFillD128))(program, slots_);
  bound_ = program.id();
}

template <class T, int N>
const T* BatchFrame<T, N>::run(int lanes) {
  // HWY_DYNAMIC_DISPATCH's table (which follows the targets a test forces), by the quarter of
  // the frame run.
  const int quarter = frame_quarter<N>(lanes);
  if constexpr (std::is_same_v<T, float>) {
    if constexpr (N == 64) {
      (quarter == 0 ? HWY_DYNAMIC_DISPATCH(FrameF64x32) : HWY_DYNAMIC_DISPATCH(FrameF64))(*program_, slots_);
    } else {
      switch (quarter) {
        case 0: HWY_DYNAMIC_DISPATCH(FrameF128x32)(*program_, slots_); break;
        case 1: HWY_DYNAMIC_DISPATCH(FrameF128x64)(*program_, slots_); break;
        case 2: HWY_DYNAMIC_DISPATCH(FrameF128x96)(*program_, slots_); break;
        default: HWY_DYNAMIC_DISPATCH(FrameF128)(*program_, slots_); break;
      }
    }
  } else {
    if constexpr (N == 64) {
      (quarter == 0 ? HWY_DYNAMIC_DISPATCH(FrameD64x32) : HWY_DYNAMIC_DISPATCH(FrameD64))(*program_, slots_);
    } else {
      switch (quarter) {
        case 0: HWY_DYNAMIC_DISPATCH(FrameD128x32)(*program_, slots_); break;
        case 1: HWY_DYNAMIC_DISPATCH(FrameD128x64)(*program_, slots_); break;
        case 2: HWY_DYNAMIC_DISPATCH(FrameD128x96)(*program_, slots_); break;
        default: HWY_DYNAMIC_DISPATCH(FrameD128)(*program_, slots_); break;
      }
    }
  }
  return slots_ + size_t{program_->result()} * N;
}

template <class T, int N>
const T* BatchFrame<T, N>::run(BatchIsa isa, int lanes) {
  entries(usable(isa))->frame<T, N>(lanes)(*program_, slots_);
  return slots_ + size_t{program_->result()} * N;
}

template class BatchFrame<float, 64>;
template class BatchFrame<double, 64>;
template class BatchFrame<float, 128>;
template class BatchFrame<double, 128>;

#define ZS_INSTANTIATE(T, N)                                                                      \
  template void eval_batch<T, N>(BatchIsa, const TapeProgram&, const T*, const T*, const T*, T*); \
  template void eval_batch<T, N>(const TapeProgram&, const T*, const T*, const T*, T*);           \
  template void eval_batch<T, N>(const Tape&, const T*, const T*, const T*, T*);
ZS_INSTANTIATE(float, 4)
ZS_INSTANTIATE(float, 8)
ZS_INSTANTIATE(float, 16)
ZS_INSTANTIATE(float, 64)
ZS_INSTANTIATE(double, 4)
ZS_INSTANTIATE(double, 8)
ZS_INSTANTIATE(double, 16)
ZS_INSTANTIATE(double, 64)
#undef ZS_INSTANTIATE

}  // namespace zs::expr
#endif  // HWY_ONCE
