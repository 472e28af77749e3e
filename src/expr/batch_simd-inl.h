// expr/batch_simd-inl.h: what the two Highway interpreters (expr/batch_eval.cpp, the values;
// expr/batch_gradient.cpp, f and ∇f) share, per target: which ops have an exact vector body,
// floor with the sign of zero kept, and ipow's squaring schedule. Included once per target by each file's foreach_target pass,
// hence Highway's toggled include guard instead of #pragma once.
#if defined(ZS_EXPR_BATCH_SIMD_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef ZS_EXPR_BATCH_SIMD_INL_H_
#undef ZS_EXPR_BATCH_SIMD_INL_H_
#else
#define ZS_EXPR_BATCH_SIMD_INL_H_
#endif

#include "expr/opcodes.h"
#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace zs::expr {
namespace HWY_NAMESPACE {

/// The ops both interpreters run as vector code that rounds as the scalar interpreter does
/// (LENGTH2/3 within 1 ulp: a fused sum of squares); POW_INT too in the gradient, whose
/// schedule of products the value interpreter keeps apart. The rest run lane by lane or through
/// the vector math of batch_eval.cpp.
constexpr bool exact_vector_op(Op op) {
  switch (op) {
    case Op::NEG:
    case Op::ADD:
    case Op::SUB:
    case Op::MUL:
    case Op::DIV:
    case Op::SQRT:
    case Op::ABS:
    case Op::SIGN:
    case Op::FLOOR:
    case Op::MIN:
    case Op::MAX:
    case Op::MOD:
    case Op::LENGTH2:
    case Op::LENGTH3:
    case Op::CLAMP:
    case Op::SMIN:
      return true;
    default:
      return false;
  }
}

/// floor(x), the sign of zero kept: Highway 1.0.3's HWY_SCALAR Floor turns −0 into +0 (caught by
/// the tests, which run every target), so that target copies the sign back (floor(x) always has
/// the sign of x).
template <class V>
HWY_INLINE V vfloor(V x) {
#if HWY_TARGET == HWY_SCALAR
  return hwy::HWY_NAMESPACE::CopySign(hwy::HWY_NAMESPACE::Floor(x), x);
#else
  return hwy::HWY_NAMESPACE::Floor(x);
#endif
}

/// x^m for m ≥ 1 by zs::ipow's squaring schedule (math/dual.h), the same in every lane: the
/// lowest set bit's square first, then a square per bit and a product per set bit, so each lane
/// rounds as the scalar ipow does.
template <class V>
HWY_INLINE V ipow_schedule(V x, unsigned m) {
  while ((m & 1u) == 0u) {
    x = x * x;
    m >>= 1;
  }
  V r = x;
  m >>= 1;
  while (m != 0u) {
    x = x * x;
    if (m & 1u) r = r * x;
    m >>= 1;
  }
  return r;
}

}  // namespace HWY_NAMESPACE
}  // namespace zs::expr
HWY_AFTER_NAMESPACE();

#endif  // ZS_EXPR_BATCH_SIMD_INL_H_
