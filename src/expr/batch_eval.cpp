// The batched interpreter: one pass over the tape, each instruction applied to N lanes by a
// fixed-length loop that the compiler vectorises. Every lane computes the very op_<ID> of
// opcodes.h that the scalar interpreter calls (POW_INT and SMIN are rewritten branch-free, in
// the same operation order), so a lane equals the scalar result bit for bit; tests/expr/
// batch_eval_test.cpp checks every op on random, NaN and ±inf lanes.
//
// Why no SIMD library: the ops that vectorise (+ − × ÷, sqrt, abs, floor, min/max, selects) are
// what GCC's vectoriser makes of these loops anyway, and the ones that do not (sin, exp, pow …)
// must call libm lane by lane to stay bit-identical, which rules out xsimd's, Eigen's or SLEEF's
// vector versions. What is left is run-time dispatch, two target attributes below.
//
// No FMA: the AVX2 body is compiled for "avx2" alone and this file with -ffp-contract=off
// (CMakeLists.txt), so a*a + b*b in LENGTH2 rounds twice, as in the scalar build.
#include "expr/batch_eval.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

namespace zs::expr {

namespace {

// Small tapes keep their slots on the stack: 16 KiB is 128 slots of 16 doubles, 256 of 8.
constexpr size_t stack_bytes = 16384;

#define ZS_ALWAYS_INLINE inline __attribute__((always_inline))

// r, a, b, c point into one slot buffer; r is never an operand (operands precede it on the
// tape), and operands are only read, so restrict holds even when a == b.
template <int N, class T, class F>
ZS_ALWAYS_INLINE void lanes(T* __restrict r, const T* __restrict a, F f) {
  for (int l = 0; l < N; ++l) r[l] = f(a[l]);
}
template <int N, class T, class F>
ZS_ALWAYS_INLINE void lanes(T* __restrict r, const T* __restrict a, const T* __restrict b, F f) {
  for (int l = 0; l < N; ++l) r[l] = f(a[l], b[l]);
}
template <int N, class T, class F>
ZS_ALWAYS_INLINE void lanes(T* __restrict r, const T* __restrict a, const T* __restrict b,
                            const T* __restrict c, F f) {
  for (int l = 0; l < N; ++l) r[l] = f(a[l], b[l], c[l]);
}

/// op_POW_INT on N lanes: the exponent is the same in every lane, so ipow's squaring schedule is
/// too, and runs as whole-vector multiplications in the order ipow (math/dual.h) does them.
template <int N, class T>
ZS_ALWAYS_INLINE void pow_int(T* __restrict r, const T* __restrict a, double k) {
  if (k == 2) {
    for (int l = 0; l < N; ++l) r[l] = a[l] * a[l];
    return;
  }
  const int n = static_cast<int>(k);
  if (n == 0) {
    for (int l = 0; l < N; ++l) r[l] = T(1);
    return;
  }
  T x[N];
  for (int l = 0; l < N; ++l) x[l] = a[l];
  unsigned m = n < 0 ? 0u - static_cast<unsigned>(n) : static_cast<unsigned>(n);
  while ((m & 1u) == 0u) {
    for (int l = 0; l < N; ++l) x[l] *= x[l];
    m >>= 1;
  }
  for (int l = 0; l < N; ++l) r[l] = x[l];
  m >>= 1;
  while (m != 0u) {
    for (int l = 0; l < N; ++l) x[l] *= x[l];
    if (m & 1u)
      for (int l = 0; l < N; ++l) r[l] *= x[l];
    m >>= 1;
  }
  if (n < 0)
    for (int l = 0; l < N; ++l) r[l] = T(1) / r[l];
}

// The selecting ops (min, max, sign, clamp, smin) in GCC vector extensions: the vectoriser
// left them scalar in the unrolled lane loops, while a vector ?: is always a compare and a blend.
// Each mirrors its op_<ID> of opcodes.h / math/dual.h expression by expression.
// Vectors are one register wide (B bytes: 16 for SSE2, 32 for AVX2); wider ones the compiler
// splits, and it split a 64-byte min into scalar minsd.
template <class T, int B>
struct Vector {
  typedef T type __attribute__((vector_size(B)));
};
template <class T, int B>
using vec = typename Vector<T, B>::type;

template <class V>
ZS_ALWAYS_INLINE V load(const void* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class V>
ZS_ALWAYS_INLINE void store(void* p, V v) {
  std::memcpy(p, &v, sizeof v);
}
/// zs::min: b < a ? b : a (a on ties and when either is NaN and b < a fails).
template <class V>
ZS_ALWAYS_INLINE V vmin(V a, V b) {
  return b < a ? b : a;
}
/// zs::max: a < b ? b : a.
template <class V>
ZS_ALWAYS_INLINE V vmax(V a, V b) {
  return a < b ? b : a;
}
/// std::abs on floats: the sign bit cleared (NaN payloads kept), as fabs does.
template <class T, int B>
ZS_ALWAYS_INLINE vec<T, B> vabs(vec<T, B> x) {
  using Bits = std::conditional_t<sizeof(T) == 8, int64_t, int32_t>;
  typedef Bits bits __attribute__((vector_size(B)));
  const bits magnitude = ~(bits{} + std::numeric_limits<Bits>::min());  // all but the sign bit
  return reinterpret_cast<vec<T, B>>(reinterpret_cast<bits>(x) & magnitude);
}

/// The ops select_op computes.
constexpr bool selects(Op op) {
  return op == Op::MIN || op == Op::MAX || op == Op::ABS || op == Op::SIGN || op == Op::CLAMP ||
         op == Op::SMIN;
}

template <Op op, class T, int B>
ZS_ALWAYS_INLINE vec<T, B> select_vec(vec<T, B> a, vec<T, B> b, vec<T, B> c) {
  using V = vec<T, B>;
  const V zero = V{} + T(0), one = V{} + T(1);
  if constexpr (op == Op::MIN) {
    return vmin(a, b);
  } else if constexpr (op == Op::MAX) {
    return vmax(a, b);
  } else if constexpr (op == Op::ABS) {
    return vabs<T, B>(a);
  } else if constexpr (op == Op::SIGN) {
    // zs::sign: x > 0 ? 1 : (x < 0 ? −1 : x).
    return a > zero ? one : (a < zero ? -one : a);
  } else if constexpr (op == Op::CLAMP) {
    // op_CLAMP: min(max(a, lo), hi).
    return vmin(vmax(a, b), c);
  } else {
    static_assert(op == Op::SMIN);
    // op_SMIN with k = c: both sides in every lane, k > 0 selects (the unused side may be NaN
    // or inf, which traps nothing).
    const V m = vmin(a, b);
    const V h = vmax(c - vabs<T, B>(a - b), zero) / c;
    const V blended = m - h * h * c * T(0.25);
    return c > zero ? blended : m;
  }
}

template <Op op, int N, int B, class T>
ZS_ALWAYS_INLINE void select_op(T* r, const T* a, const T* b, const T* c) {
  constexpr int width = std::min(B, N * int{sizeof(T)});  // 4 floats fill half an AVX register
  using V = vec<T, width>;
  constexpr int per = width / int{sizeof(T)};
  static_assert(N % per == 0);
  for (int l = 0; l < N; l += per)
    store(r + l, select_vec<op, T, width>(load<V>(a + l), load<V>(b + l), load<V>(c + l)));
}

template <class T, int N, int B>
ZS_ALWAYS_INLINE void run(const Instruction* code, size_t n, uint32_t result, T* s, const T* x,
                          const T* y, const T* z, T* out) {
  for (int l = 0; l < N; ++l) {
    s[l] = x[l];
    s[N + l] = y[l];
    s[2 * N + l] = z[l];
  }
  for (size_t i = 3; i < n; ++i) {
    const Instruction& in = code[i];
    T* r = s + i * N;
    const T* a = s + size_t{in.a} * N;
    const T* b = s + size_t{in.b} * N;
    const T* c = s + size_t{in.c} * N;
    switch (in.op) {
#define ZS_BATCH_V(ID) \
  case Op::ID:         \
    break;  // only in slots 0..2, filled above
#define ZS_BATCH_K(ID)                        \
  case Op::ID: {                              \
    const T value = op_##ID<T>(in.k);         \
    for (int l = 0; l < N; ++l) r[l] = value; \
  } break;
#define ZS_BATCH_A(ID)                                   \
  case Op::ID:                                           \
    if constexpr (selects(Op::ID))                       \
      select_op<Op::ID, N, B>(r, a, b, c);               \
    else                                                 \
      lanes<N>(r, a, [](T u) { return op_##ID<T>(u); }); \
    break;
#define ZS_BATCH_AK(ID)     \
  case Op::ID:              \
    pow_int<N>(r, a, in.k); \
    break;
#define ZS_BATCH_AB(ID)                                             \
  case Op::ID:                                                      \
    if constexpr (selects(Op::ID))                                  \
      select_op<Op::ID, N, B>(r, a, b, c);                          \
    else                                                            \
      lanes<N>(r, a, b, [](T u, T v) { return op_##ID<T>(u, v); }); \
    break;
#define ZS_BATCH_ABC(ID)                                                       \
  case Op::ID:                                                                 \
    if constexpr (selects(Op::ID))                                             \
      select_op<Op::ID, N, B>(r, a, b, c);                                     \
    else                                                                       \
      lanes<N>(r, a, b, c, [](T u, T v, T w) { return op_##ID<T>(u, v, w); }); \
    break;
#define ZS_BATCH(ID, OPERANDS, ...) ZS_BATCH_##OPERANDS(ID)
      ZS_OPCODES(ZS_BATCH)
#undef ZS_BATCH
#undef ZS_BATCH_V
#undef ZS_BATCH_K
#undef ZS_BATCH_A
#undef ZS_BATCH_AK
#undef ZS_BATCH_AB
#undef ZS_BATCH_ABC
    }
  }
  const T* f = s + size_t{result} * N;
  for (int l = 0; l < N; ++l) out[l] = f[l];
}

// The only AK op is POW_INT; a second one would need its own case above.
static_assert([] {
  int ak = 0;
  for (const OpInfo& row : op_table) ak += row.operands == Operands::AK;
  return ak == 1 && info(Op::POW_INT).operands == Operands::AK;
}());

template <class T, int N, int B>
ZS_ALWAYS_INLINE void run_buffered(const TapeProgram& program, const T* x, const T* y, const T* z,
                                   T* out) {
  const size_t n = program.code().size();
  constexpr size_t stack_slots = stack_bytes / (sizeof(T) * N);
  if (n <= stack_slots) {
    alignas(64) T slots[stack_slots * N];
    run<T, N, B>(program.code().data(), n, program.result(), slots, x, y, z, out);
    return;
  }
  // Large tapes: one growing buffer per thread, type and width, so steady state never allocates.
  thread_local std::vector<T> scratch;
  if (scratch.size() < n * N) scratch.resize(n * N);
  run<T, N, B>(program.code().data(), n, program.result(), scratch.data(), x, y, z, out);
}

template <class T, int N>
void run_sse2(const TapeProgram& program, const T* x, const T* y, const T* z, T* out) {
  run_buffered<T, N, 16>(program, x, y, z, out);
}

template <class T, int N>
__attribute__((target("avx2"))) void run_avx2(const TapeProgram& program, const T* x, const T* y,
                                              const T* z, T* out) {
  run_buffered<T, N, 32>(program, x, y, z, out);
}

}  // namespace

BatchIsa best_batch_isa() {
  static const BatchIsa isa = __builtin_cpu_supports("avx2") ? BatchIsa::avx2 : BatchIsa::sse2;
  return isa;
}

const char* to_string(BatchIsa isa) { return isa == BatchIsa::avx2 ? "avx2" : "sse2"; }

template <class T, int N>
void eval_batch(BatchIsa isa, const TapeProgram& program, const T* x, const T* y, const T* z,
                T* out) {
  // An AVX2 request on a CPU without it runs the SSE2 code rather than fault.
  if (isa == BatchIsa::avx2 && best_batch_isa() == BatchIsa::avx2)
    run_avx2<T, N>(program, x, y, z, out);
  else
    run_sse2<T, N>(program, x, y, z, out);
}

template <class T, int N>
void eval_batch(const TapeProgram& program, const T* x, const T* y, const T* z, T* out) {
  eval_batch<T, N>(best_batch_isa(), program, x, y, z, out);
}

template <class T, int N>
void eval_batch(const Tape& tape, const T* x, const T* y, const T* z, T* out) {
  if (tape.empty()) {
    for (int l = 0; l < N; ++l) out[l] = std::numeric_limits<T>::quiet_NaN();
    return;
  }
  eval_batch<T, N>(tape.program(), x, y, z, out);
}

#define ZS_INSTANTIATE(T, N)                                                                      \
  template void eval_batch<T, N>(BatchIsa, const TapeProgram&, const T*, const T*, const T*, T*); \
  template void eval_batch<T, N>(const TapeProgram&, const T*, const T*, const T*, T*);           \
  template void eval_batch<T, N>(const Tape&, const T*, const T*, const T*, T*);
ZS_INSTANTIATE(float, 4)
ZS_INSTANTIATE(float, 8)
ZS_INSTANTIATE(float, 16)
ZS_INSTANTIATE(double, 4)
ZS_INSTANTIATE(double, 8)
ZS_INSTANTIATE(double, 16)
#undef ZS_INSTANTIATE

}  // namespace zs::expr
