// expr/sin_cos-inl.h: sin and cos of the same vector together (sin_cos_fast), for the batched
// interpreter's paired SIN and COS (expr/batch_eval.cpp). Included once per target by that
// file's foreach_target pass, hence Highway's toggled include guard instead of #pragma once.
#if defined(ZS_EXPR_SIN_COS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef ZS_EXPR_SIN_COS_INL_H_
#undef ZS_EXPR_SIN_COS_INL_H_
#else
#define ZS_EXPR_SIN_COS_INL_H_
#endif

#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace zs::expr {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

/// sin(a) and cos(a) from one reduction, for a tape's SIN and COS of the same operand
/// (TapeProgram::sincos_partners): a reduced by π/2 as Highway's Cos reduces it (q the integer
/// nearest 2a/π, rounded into the low bits of 1.5·2⁵², and π/2 in four parts of few enough bits
/// that each product with q is exact), then fdlibm's kernels on |r| ≤ π/4 (k_sin.c and k_cos.c
/// written with MulAdd: degree 13 and 14, within 0.67 and 0.74 ulp there), swapped and negated
/// by q mod 4. Two Highway calls reduce twice and run a degree-19 polynomial each. Double only.
/// The max error against long double, measured on 4·10⁶ arguments uniform and log-uniform over
/// |a| ≤ 39000: 1.46 ulp for either where MulAdd is one fused operation (AVX2, AVX-512), 1.52
/// where it is a product and a sum (SSE4, the scalar target) → 2 (tests/expr/batch_eval_test.cpp,
/// PairedSinAndCosAreWithinTheirUlp).
/// The caller sends NaN, ±inf, ±0, subnormal and |a| > 39000 lanes to libm.
template <class D, class V = hn::Vec<D>>
HWY_INLINE void sin_cos_fast(D d, V a, V& sin_a, V& cos_a) {
  static_assert(sizeof(hn::TFromD<D>) == 8);
  const hn::RebindToUnsigned<D> du;
  const V magic = hn::Set(d, 6755399441055744.0);  // 1.5·2⁵²
  const V t = hn::MulAdd(a, hn::Set(d, 0.636619772367581343076), magic);
  const V q = hn::Sub(t, magic);
  V r = hn::MulAdd(q, hn::Set(d, -0.5 * 3.1415926218032836914), a);
  r = hn::MulAdd(q, hn::Set(d, -0.5 * 3.1786509424591713469e-8), r);
  r = hn::MulAdd(q, hn::Set(d, -0.5 * 1.2246467864107188502e-16), r);
  r = hn::MulAdd(q, hn::Set(d, -0.5 * 1.2736634327021899816e-24), r);
  const V z = hn::Mul(r, r);
  // sin r = r + r³·(S1 + z·(S2 + … + z·S6))
  V ps = hn::MulAdd(z, hn::Set(d, 1.58969099521155010221e-10),
                    hn::Set(d, -2.50507602534068634195e-08));
  ps = hn::MulAdd(z, ps, hn::Set(d, 2.75573137070700676789e-06));
  ps = hn::MulAdd(z, ps, hn::Set(d, -1.98412698298579493134e-04));
  ps = hn::MulAdd(z, ps, hn::Set(d, 8.33333333332248946124e-03));
  ps = hn::MulAdd(z, ps, hn::Set(d, -1.66666666666666324348e-01));
  const V sin_r = hn::MulAdd(hn::Mul(z, r), ps, r);
  // cos r = w + (((1 − w) − z/2) + z²·(C1 + z·(C2 + … + z·C6))), w = 1 − z/2 (the rounding of
  // w carried along)
  V pc = hn::MulAdd(z, hn::Set(d, -1.13596475577881948265e-11),
                    hn::Set(d, 2.08757232129817482790e-09));
  pc = hn::MulAdd(z, pc, hn::Set(d, -2.75573143513906633035e-07));
  pc = hn::MulAdd(z, pc, hn::Set(d, 2.48015872894767294178e-05));
  pc = hn::MulAdd(z, pc, hn::Set(d, -1.38888888888741095749e-03));
  pc = hn::MulAdd(z, pc, hn::Set(d, 4.16666666666666019037e-02));
  const V one = hn::Set(d, 1.0);
  const V hz = hn::Mul(hn::Set(d, 0.5), z);
  const V w = hn::Sub(one, hz);
  const V cos_r = hn::Add(w, hn::MulAdd(hn::Mul(z, z), pc, hn::Sub(hn::Sub(one, w), hz)));
  // a = q·π/2 + r: q mod 4 picks (sin, cos) = (s, c), (c, −s), (−s, −c), (−c, s).
  const auto bits = hn::BitCast(du, t);
  const auto odd = hn::RebindMask(d, hn::TestBit(bits, hn::Set(du, 1)));
  const auto sin_negative = hn::RebindMask(d, hn::TestBit(bits, hn::Set(du, 2)));
  const auto cos_negative =
      hn::RebindMask(d, hn::TestBit(hn::Add(bits, hn::Set(du, 1)), hn::Set(du, 2)));
  const V s = hn::IfThenElse(odd, cos_r, sin_r), c = hn::IfThenElse(odd, sin_r, cos_r);
  sin_a = hn::IfThenElse(sin_negative, hn::Neg(s), s);
  cos_a = hn::IfThenElse(cos_negative, hn::Neg(c), c);
}

}  // namespace HWY_NAMESPACE
}  // namespace zs::expr
HWY_AFTER_NAMESPACE();

#endif  // ZS_EXPR_SIN_COS_INL_H_
