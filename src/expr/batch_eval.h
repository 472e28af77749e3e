// expr/batch_eval: the tape run once for N points at a time (float, double; N = 4, 8, 16 lanes),
// each lane bit-identical to TapeProgram::eval<T> at the same point. Used by the uniform march.
#pragma once

#include "expr/expr.h"
#include "expr/tape.h"

namespace zs::expr {

/// The lane counts the strategies use (bench/HISTORY.md, "SIMD tape": 4, 8 and 16 measured).
inline constexpr int batch_width_narrow = 8;
inline constexpr int batch_width_wide = 16;

/// The lane count that paid in whole renders: 16 where the tape is mostly vector arithmetic, 8
/// where libm calls (lane by lane) are at least an eighth of it, since a block's lanes past the
/// first sign change are wasted and cost the most there.
inline int batch_width_for(const TapeProgram& program) {
  return program.libm_calls() * 8 >= program.code().size() ? batch_width_narrow : batch_width_wide;
}

/// The instruction sets eval_batch has code for.
enum class BatchIsa {
  sse2,  ///< the generic x86-64 build (two doubles or four floats per instruction)
  avx2,  ///< AVX2 without FMA (four doubles or eight floats per instruction)
};

/// The best instruction set this CPU runs (decided once, by __builtin_cpu_supports).
BatchIsa best_batch_isa();
/// "sse2" or "avx2".
const char* to_string(BatchIsa isa);

/// out[l] = f(x[l], y[l], z[l]) for l < N, each exactly as program.eval<T>(x[l], y[l], z[l])
/// gives it (NaN and ±inf lanes included). Arithmetic, sqrt, abs, floor, min/max and the
/// selects run as N-wide vector code in the best instruction set of the CPU; the transcendental
/// ops call the same libm functions lane by lane, since a vector math library would round
/// differently. No FMA contraction (it would change rounding). Defined for T in {float, double}
/// and N in {4, 8, 16}; x, y, z and out need no alignment and may not overlap out.
template <class T, int N>
void eval_batch(const TapeProgram& program, const T* x, const T* y, const T* z, T* out);

/// The same on a chosen instruction set (tests run both); AVX2 on a CPU without it runs SSE2.
template <class T, int N>
void eval_batch(BatchIsa isa, const TapeProgram& program, const T* x, const T* y, const T* z,
                T* out);

/// Through a Tape; an empty tape gives NaN in every lane, as Tape::eval does.
template <class T, int N>
void eval_batch(const Tape& tape, const T* x, const T* y, const T* z, T* out);

}  // namespace zs::expr
