// expr/batch_eval: the tape run once for N points at a time (float, double; N = 4, 8, 16 lanes,
// and 64 for the blocks of the wide march) on Google Highway, dispatched at run time to the
// best instruction set of the CPU. Each lane is TapeProgram::eval<T> at the same point to within
// the tolerances stated in batch_eval.cpp (the arithmetic is exact, the vector transcendentals
// are a few ulp). Used by the uniform march.
#pragma once

#include <memory>
#include <vector>

#include "expr/expr.h"
#include "expr/tape.h"

namespace zs::expr {

/// The lane counts the strategies use (bench/HISTORY.md, "SIMD tape": 4, 8 and 16 measured).
inline constexpr int batch_width_narrow = 8;
inline constexpr int batch_width_wide = 16;

/// The lane count that paid in whole renders: 16 where the tape is mostly vector code, 8 where
/// the ops still run lane by lane (pow, atan2: TapeProgram::libm_calls) are at least an
/// eighth of it, since a block's lanes past the first sign change are wasted and cost the most
/// there.
inline int batch_width_for(const TapeProgram& program) {
  return program.libm_calls() * 8 >= program.code().size() ? batch_width_narrow : batch_width_wide;
}

/// The Highway targets eval_batch and eval_batch_gradient are compiled for (one source,
/// hwy/foreach_target.h), narrowest first.
enum class BatchIsa {
  scalar,  ///< Highway's HWY_SCALAR, one lane a vector: any x86-64 (Highway 1.0.3's baseline there)
  sse4,    ///< SSE4.2 (two doubles or four floats a register)
  avx2,    ///< AVX2 + FMA (four doubles or eight floats)
  avx3,    ///< AVX-512 F/VL/DQ/BW (eight doubles or sixteen floats)
};

/// The best target this CPU runs (Highway's own choice, hwy::SupportedTargets).
BatchIsa best_batch_isa();
/// Every target compiled in that this CPU runs, narrowest first (what the tests loop over).
std::vector<BatchIsa> batch_isas();
/// "scalar", "sse4", "avx2" or "avx3".
const char* to_string(BatchIsa isa);

/// out[l] = f(x[l], y[l], z[l]) for l < N: program.eval<T>(x[l], y[l], z[l]) to within the
/// tolerances of batch_eval.cpp, with NaN and ±inf in the same lanes. Every op runs as N-wide
/// vector code in the best target of the CPU (HWY_DYNAMIC_DISPATCH) except pow and atan2,
/// which call libm lane by lane; sin, cos, tan, asin, acos, atan, exp and log are Highway's vector
/// versions inside their accurate ranges and libm outside them. Defined for T in {float, double}
/// and N in {4, 8, 16, 64} (64: what BatchFrame is checked against, zs_bench_eval; each width
/// is another copy of the interpreter per target, so only the widths in use); x, y, z and out need
/// no alignment and may not overlap out.
template <class T, int N>
void eval_batch(const TapeProgram& program, const T* x, const T* y, const T* z, T* out);

/// The same on a chosen target (tests and benchmarks run each); a target this CPU cannot run
/// runs the best one below it.
template <class T, int N>
void eval_batch(BatchIsa isa, const TapeProgram& program, const T* x, const T* y, const T* z,
                T* out);

/// Through a Tape; an empty tape gives NaN in every lane, as Tape::eval does.
template <class T, int N>
void eval_batch(const Tape& tape, const T* x, const T* y, const T* z, T* out);

/// One tape's slots for blocks of N lanes, kept from block to block: the constants are written
/// once, when the frame is made, and a caller writes a block's coordinates straight into the
/// slots of x, y and z and reads f from its slot. eval_batch copies the coordinates in, the
/// constants and f out for every block; on a short tape those stores are a third of the
/// interpreter's (Barth's sextic: 25 instructions, four of them constants). Each lane is
/// eval_batch's value at the same point, bit for bit. Defined for T in {float, double} and
/// N = 64 or 128 (roots/march_wide's blocks); a frame runs its first 32, 64 or 96 lanes alone
/// when a block has no more. The tape must outlive the frame.
template <class T, int N>
class BatchFrame {
 public:
  explicit BatchFrame(const TapeProgram& program);

  /// The frame for `program` from now on: its constants are written again only when the
  /// program is another's (TapeProgram::id), so a frame kept per thread (roots/march_wide)
  /// writes them once per tape, not once per wide search.
  void bind(const TapeProgram& program);

  /// Where a block's coordinates go: N lanes each.
  T* x() { return slots_; }
  T* y() { return slots_ + N; }
  T* z() { return slots_ + 2 * N; }

  /// f at the block's points, the first `lanes` of N (valid until the next run or the frame's
  /// end), on the best target of the CPU. The tape runs over the first `lanes` rounded up to a
  /// multiple of 32: a block of 40 lanes costs about what 64 cost, not what 128 do.
  const T* run(int lanes = N);
  /// The same on a chosen target (tests).
  const T* run(BatchIsa isa, int lanes = N);

 private:
  // Slots on the frame itself up to this many bytes (a short tape: 28 slots of N doubles),
  // on the heap beyond.
  static constexpr size_t inline_bytes = 14336 * N / 64;
  static constexpr size_t inline_slots = inline_bytes / (sizeof(T) * N);

  const TapeProgram* program_;
  uint64_t bound_ = 0;  ///< the id of the program whose constants the slots hold
  std::unique_ptr<T[]> heap_;
  size_t heap_slots_ = 0;
  T* slots_;
  alignas(64) T inline_[inline_slots * N];
};

}  // namespace zs::expr
