// expr/batch_gradient: f and ∇f for N points in one pass over the tape (Dual<double,3> lanes),
// each lane bit-identical to TapeProgram::eval<Dual<double,3>> seeded with the variables x, y, z.
// Used by ImplicitObject::surfaces_at, the normals of several hits on one object at once.
#pragma once

#include "expr/batch_eval.h"
#include "expr/tape.h"
#include "math/dual.h"

namespace zs::expr {

/// out[l] = f at (x[l], y[l], z[l]) with its gradient, for l < N, exactly as
/// program.eval(Dual::variable(x[l], 0), Dual::variable(y[l], 1), Dual::variable(z[l], 2))
/// gives it (NaN and ±inf lanes included). The value and the three partials of every slot run as
/// N-wide vector code in `isa` (the same operation order as math/dual.h, no FMA); libm-based ops
/// (sin … log, pow, atan2, floor, mod) run the scalar Dual code lane by lane. Defined for
/// N in {4, 8}; no alignment needed; out may not overlap the inputs.
template <int N>
void eval_batch_gradient(BatchIsa isa, const TapeProgram& program, const double* x,
                         const double* y, const double* z, Dual<double, 3>* out);

/// The same on the best instruction set of the CPU.
template <int N>
void eval_batch_gradient(const TapeProgram& program, const double* x, const double* y,
                         const double* z, Dual<double, 3>* out);

/// Through a Tape; an empty tape gives the constant NaN in every lane, as Tape::eval does.
template <int N>
void eval_batch_gradient(const Tape& tape, const double* x, const double* y, const double* z,
                         Dual<double, 3>* out);

}  // namespace zs::expr
