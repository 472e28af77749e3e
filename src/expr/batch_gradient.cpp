// The batched gradient interpreter: one pass over the tape, each slot a Dual<double,3> for N
// lanes stored as four rows (value, ∂x, ∂y, ∂z) of N doubles. The arithmetic ops are written in
// GCC vector extensions one register wide, each the expression of math/dual.h term by term
// (operator*= computes d·b.v + v·b.d, chain() keeps a zero derivative zero, …), so a lane rounds
// as the scalar Dual does; the libm ops call the scalar op_<ID><Dual> on each lane, which is the
// scalar interpreter's own code. tests/expr/batch_gradient_test.cpp compares every op bit for bit.
//
// No FMA: this file is compiled with -ffp-contract=off (CMakeLists.txt) and the AVX2 body for
// "avx2" alone, as expr/batch_eval.cpp.
#include "expr/batch_gradient.h"

#include <cstdint>
#include <cstring>
#include <limits>
#include <utility>
#include <vector>

namespace zs::expr {

namespace {

using D = Dual<double, 3>;

// Small tapes keep their slots on the stack: 32 KiB is 128 slots of 8 lanes, 256 of 4.
constexpr size_t stack_bytes = 32768;

#define ZS_ALWAYS_INLINE inline __attribute__((always_inline))

template <int B>
struct Vector {
  typedef double type __attribute__((vector_size(B)));
};
template <int B>
using vec = typename Vector<B>::type;
template <int B>
struct Bits {
  typedef int64_t type __attribute__((vector_size(B)));
};
template <int B>
using bits = typename Bits<B>::type;

/// One register's worth of lanes of a Dual<double,3>.
template <int B>
struct DV {
  vec<B> v, d[3];
};

template <int N, int B>
ZS_ALWAYS_INLINE DV<B> load(const double* slot, int l) {
  DV<B> r;
  std::memcpy(&r.v, slot + l, sizeof r.v);
  for (int j = 0; j < 3; ++j) std::memcpy(&r.d[j], slot + (j + 1) * N + l, sizeof r.v);
  return r;
}
template <int N, int B>
ZS_ALWAYS_INLINE void store(double* slot, int l, const DV<B>& r) {
  std::memcpy(slot + l, &r.v, sizeof r.v);
  for (int j = 0; j < 3; ++j) std::memcpy(slot + (j + 1) * N + l, &r.d[j], sizeof r.v);
}

template <int N>
ZS_ALWAYS_INLINE D lane(const double* slot, int l) {
  D r;
  r.v = slot[l];
  for (int j = 0; j < 3; ++j) r.d[j] = slot[(j + 1) * N + l];
  return r;
}
template <int N>
ZS_ALWAYS_INLINE void set_lane(double* slot, int l, const D& r) {
  slot[l] = r.v;
  for (int j = 0; j < 3; ++j) slot[(j + 1) * N + l] = r.d[j];
}

template <int B>
ZS_ALWAYS_INLINE vec<B> splat(double c) {
  return c - vec<B>{};  // c − (+0) is c for every c; (+0) + c would turn −0 into +0
}

/// std::abs: the sign bit cleared.
template <int B>
ZS_ALWAYS_INLINE vec<B> vabs(vec<B> x) {
  const bits<B> magnitude = bits<B>{} + std::numeric_limits<int64_t>::max();  // all but the sign
  return reinterpret_cast<vec<B>>(reinterpret_cast<bits<B>>(x) & magnitude);
}
/// zs::sign: x > 0 ? 1 : (x < 0 ? −1 : x).
template <int B>
ZS_ALWAYS_INLINE vec<B> vsign(vec<B> x) {
  const vec<B> zero{}, one = splat<B>(1);
  return x > zero ? one : (x < zero ? -one : x);
}
template <int B>
ZS_ALWAYS_INLINE vec<B> vsqrt(vec<B> x) {
  vec<B> r;
  for (int j = 0; j < B / 8; ++j) r[j] = __builtin_sqrt(x[j]);
  return r;
}
/// zs::ipow on a scalar (n ≥ 0): the same squaring schedule in every lane.
template <int B>
ZS_ALWAYS_INLINE vec<B> vipow(vec<B> x, int n) {
  if (n == 0) return splat<B>(1);
  unsigned m = static_cast<unsigned>(n);
  while ((m & 1u) == 0u) {
    x *= x;
    m >>= 1;
  }
  vec<B> r = x;
  m >>= 1;
  while (m != 0u) {
    x *= x;
    if (m & 1u) r *= x;
    m >>= 1;
  }
  return r;
}

// ---- the Dual operations of math/dual.h, expression for expression ----

template <int B>
ZS_ALWAYS_INLINE DV<B> constant(vec<B> c) {
  return {c, {vec<B>{}, vec<B>{}, vec<B>{}}};
}
template <int B>
ZS_ALWAYS_INLINE DV<B> add(const DV<B>& a, const DV<B>& b) {
  DV<B> r;
  r.v = a.v + b.v;
  for (int i = 0; i < 3; ++i) r.d[i] = a.d[i] + b.d[i];
  return r;
}
template <int B>
ZS_ALWAYS_INLINE DV<B> sub(const DV<B>& a, const DV<B>& b) {
  DV<B> r;
  r.v = a.v - b.v;
  for (int i = 0; i < 3; ++i) r.d[i] = a.d[i] - b.d[i];
  return r;
}
/// operator*=: d = d·b.v + v·b.d, then v·b.v.
template <int B>
ZS_ALWAYS_INLINE DV<B> mul(const DV<B>& a, const DV<B>& b) {
  DV<B> r;
  for (int i = 0; i < 3; ++i) r.d[i] = a.d[i] * b.v + a.v * b.d[i];
  r.v = a.v * b.v;
  return r;
}
/// operator/=: q = v/b.v, inv = 1/b.v, d = (d − q·b.d)·inv.
template <int B>
ZS_ALWAYS_INLINE DV<B> div(const DV<B>& a, const DV<B>& b) {
  DV<B> r;
  const vec<B> q = a.v / b.v;
  const vec<B> inv = splat<B>(1) / b.v;
  for (int i = 0; i < 3; ++i) r.d[i] = (a.d[i] - q * b.d[i]) * inv;
  r.v = q;
  return r;
}
/// dual_detail::chain: a zero derivative stays zero whatever the slope.
template <int B>
ZS_ALWAYS_INLINE DV<B> chain(const DV<B>& a, vec<B> value, vec<B> slope) {
  DV<B> r;
  r.v = value;
  const vec<B> zero{};
  for (int i = 0; i < 3; ++i) r.d[i] = a.d[i] == zero ? zero : a.d[i] * slope;
  return r;
}
template <int B>
ZS_ALWAYS_INLINE DV<B> chain_finite(const DV<B>& a, vec<B> value, vec<B> slope) {
  DV<B> r;
  r.v = value;
  for (int i = 0; i < 3; ++i) r.d[i] = a.d[i] * slope;
  return r;
}
template <int B>
ZS_ALWAYS_INLINE DV<B> pick(const DV<B>& yes, const DV<B>& no, vec<B> lhs, vec<B> rhs) {
  // Whole Duals: `yes` in the lanes where lhs < rhs, `no` elsewhere (NaN compares false).
  DV<B> r;
  const auto m = lhs < rhs;
  r.v = m ? yes.v : no.v;
  for (int i = 0; i < 3; ++i) r.d[i] = m ? yes.d[i] : no.d[i];
  return r;
}
/// zs::min: b.v < a.v ? b : a.
template <int B>
ZS_ALWAYS_INLINE DV<B> dmin(const DV<B>& a, const DV<B>& b) {
  return pick(b, a, b.v, a.v);
}
/// zs::max: a.v < b.v ? b : a.
template <int B>
ZS_ALWAYS_INLINE DV<B> dmax(const DV<B>& a, const DV<B>& b) {
  return pick(b, a, a.v, b.v);
}
template <int B>
ZS_ALWAYS_INLINE DV<B> dsqrt(const DV<B>& a) {
  const vec<B> s = vsqrt<B>(a.v);
  return chain(a, s, splat<B>(0.5) / s);
}
template <int B>
ZS_ALWAYS_INLINE DV<B> dabs(const DV<B>& a) {
  return chain_finite(a, vabs<B>(a.v), vsign<B>(a.v));
}
/// op_POW_INT: a·a for k = 2, else ipow(Dual, n) (1/ipow(a, −n) below zero).
template <int B>
ZS_ALWAYS_INLINE DV<B> dpow_int(const DV<B>& a, double k) {
  if (k == 2) return mul(a, a);
  const int n = static_cast<int>(k);
  if (n == 0) return constant<B>(splat<B>(1));
  const int m = n < 0 ? -n : n;
  const vec<B> below = vipow<B>(a.v, m - 1);
  const DV<B> p = chain_finite(a, below * a.v, splat<B>(static_cast<double>(m)) * below);
  if (n > 0) return p;
  // operator/(T, Dual): q = 1/b.v, k = −q/b.v, d = k·b.d.
  DV<B> r;
  const vec<B> q = splat<B>(1) / p.v;
  const vec<B> slope = -q / p.v;
  r.v = q;
  for (int i = 0; i < 3; ++i) r.d[i] = slope * p.d[i];
  return r;
}
/// op_SMIN for every lane both ways, selected on k.v > 0 (the scalar's branch).
template <int B>
ZS_ALWAYS_INLINE DV<B> dsmin(const DV<B>& a, const DV<B>& b, const DV<B>& k) {
  const DV<B> m = dmin(a, b);
  const DV<B> h = div(dmax(sub(k, dabs(sub(a, b))), constant<B>(vec<B>{})), k);
  const DV<B> blended = sub(m, mul(mul(mul(h, h), k), constant<B>(splat<B>(0.25))));
  const auto positive = k.v > vec<B>{};
  DV<B> r;
  r.v = positive ? blended.v : m.v;
  for (int i = 0; i < 3; ++i) r.d[i] = positive ? blended.d[i] : m.d[i];
  return r;
}

/// Whether an op has a vector body above (the rest run lane by lane).
constexpr bool vectorised(Op op) {
  switch (op) {
    case Op::NEG:
    case Op::ADD:
    case Op::SUB:
    case Op::MUL:
    case Op::DIV:
    case Op::POW_INT:
    case Op::SQRT:
    case Op::ABS:
    case Op::SIGN:
    case Op::MIN:
    case Op::MAX:
    case Op::LENGTH2:
    case Op::LENGTH3:
    case Op::CLAMP:
    case Op::SMIN:
      return true;
    default:
      return false;
  }
}

template <Op op, int B>
ZS_ALWAYS_INLINE DV<B> vector_op(const DV<B>& a, const DV<B>& b, const DV<B>& c, double k) {
  if constexpr (op == Op::NEG) {
    DV<B> r;
    r.v = -a.v;
    for (int i = 0; i < 3; ++i) r.d[i] = -a.d[i];
    return r;
  } else if constexpr (op == Op::ADD) {
    return add(a, b);
  } else if constexpr (op == Op::SUB) {
    return sub(a, b);
  } else if constexpr (op == Op::MUL) {
    return mul(a, b);
  } else if constexpr (op == Op::DIV) {
    return div(a, b);
  } else if constexpr (op == Op::POW_INT) {
    return dpow_int(a, k);
  } else if constexpr (op == Op::SQRT) {
    return dsqrt(a);
  } else if constexpr (op == Op::ABS) {
    return dabs(a);
  } else if constexpr (op == Op::SIGN) {
    return constant<B>(vsign<B>(a.v));
  } else if constexpr (op == Op::MIN) {
    return dmin(a, b);
  } else if constexpr (op == Op::MAX) {
    return dmax(a, b);
  } else if constexpr (op == Op::LENGTH2) {
    return dsqrt(add(mul(a, a), mul(b, b)));
  } else if constexpr (op == Op::LENGTH3) {
    return dsqrt(add(add(mul(a, a), mul(b, b)), mul(c, c)));
  } else if constexpr (op == Op::CLAMP) {
    return dmin(dmax(a, b), c);
  } else {
    static_assert(op == Op::SMIN);
    return dsmin(a, b, c);
  }
}

/// One op on all N lanes, a register's worth at a time.
template <Op op, int N, int B>
ZS_ALWAYS_INLINE void vector_lanes(double* r, const double* a, const double* b, const double* c,
                                   double k) {
  for (int l = 0; l < N; l += B / 8)
    store<N, B>(r, l, vector_op<op, B>(load<N, B>(a, l), load<N, B>(b, l), load<N, B>(c, l), k));
}

template <int N, int B>
ZS_ALWAYS_INLINE void run(const Instruction* code, size_t n, uint32_t result, double* s,
                          const double* x, const double* y, const double* z, D* out) {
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
#define ZS_GRAD_K(ID)                                                                  \
  case Op::ID: {                                                                       \
    /* op_CONST<Dual>(k) is (k; 0, 0, 0): whole-register stores, so the loads of the   \
       ops that read it soon after forward from them (scalar stores would stall those). */ \
    static_assert(Op::ID == Op::CONST);                                                \
    for (int l = 0; l < N; l += B / 8) store<N, B>(r, l, constant<B>(splat<B>(ins.k))); \
  } break;
#define ZS_GRAD_ANY(ID)                                                                     \
  case Op::ID:                                                                            \
    if constexpr (vectorised(Op::ID))                                                     \
      vector_lanes<Op::ID, N, B>(r, a, b, c, ins.k);                                      \
    else                                                                                  \
      for (int l = 0; l < N; ++l)                                                         \
        set_lane<N>(r, l, apply<D>(Op::ID, lane<N>(a, l), lane<N>(b, l), lane<N>(c, l), ins.k)); \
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

template <int N, int B>
ZS_ALWAYS_INLINE void run_buffered(const TapeProgram& program, const double* x, const double* y,
                                   const double* z, D* out) {
  const size_t n = program.code().size();
  constexpr size_t stack_slots = stack_bytes / (sizeof(double) * 4 * N);
  if (n <= stack_slots) {
    alignas(64) double slots[stack_slots * 4 * N];
    run<N, B>(program.code().data(), n, program.result(), slots, x, y, z, out);
    return;
  }
  // Large tapes: one growing buffer per thread and width, so steady state never allocates.
  thread_local std::vector<double> scratch;
  if (scratch.size() < n * 4 * N) scratch.resize(n * 4 * N);
  run<N, B>(program.code().data(), n, program.result(), scratch.data(), x, y, z, out);
}

template <int N>
void run_sse2(const TapeProgram& program, const double* x, const double* y, const double* z,
              D* out) {
  run_buffered<N, 16>(program, x, y, z, out);
}

template <int N>
__attribute__((target("avx2"))) void run_avx2(const TapeProgram& program, const double* x,
                                              const double* y, const double* z, D* out) {
  run_buffered<N, 32>(program, x, y, z, out);
}

}  // namespace

template <int N>
void eval_batch_gradient(BatchIsa isa, const TapeProgram& program, const double* x,
                         const double* y, const double* z, D* out) {
  if (isa == BatchIsa::avx2 && best_batch_isa() == BatchIsa::avx2) {
    // AVX2 runs 8 lanes as two passes of 4: in one pass of two registers per row GCC 12 kept the
    // Duals in memory and ran at the scalar interpreter's speed, a quarter of the 4-lane pass
    // (bench/HISTORY.md, "Gradients").
    for (int l = 0; l < N; l += 4) run_avx2<4>(program, x + l, y + l, z + l, out + l);
  } else {
    run_sse2<N>(program, x, y, z, out);
  }
}

template <int N>
void eval_batch_gradient(const TapeProgram& program, const double* x, const double* y,
                         const double* z, D* out) {
  eval_batch_gradient<N>(best_batch_isa(), program, x, y, z, out);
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
