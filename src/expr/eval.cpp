// The interpreter, and the one list of number types a tape evaluates (the explicit instantiations
// at the bottom): adding a type means adding it there, with the zs:: functions it needs.
#include <limits>
#include <vector>

#include "expr/expr.h"
#include "expr/tape.h"
#include "math/interval.h"
#include "math/interval_dual.h"
#include "math/jet.h"

namespace zs::expr {

namespace {

// Small tapes run in a stack buffer (no allocation, no TLS lookup); 8 KiB holds 256 Dual<double,3>
// or 1024 doubles, far more than any catalog surface needs.
constexpr size_t stack_bytes = 8192;

template <class T>
inline T run(const Instruction* code, size_t n, uint32_t result, T* s, const T& x, const T& y,
             const T& z) {
  s[0] = x;
  s[1] = y;
  s[2] = z;
  for (size_t i = 3; i < n; ++i) {
    const Instruction& in = code[i];
    switch (in.op) {
#define ZS_RUN_V(ID) \
  case Op::ID:       \
    break;  // only in slots 0..2, filled above
#define ZS_RUN_K(ID)         \
  case Op::ID:               \
    s[i] = op_##ID<T>(in.k); \
    break;
#define ZS_RUN_A(ID)            \
  case Op::ID:                  \
    s[i] = op_##ID<T>(s[in.a]); \
    break;
#define ZS_RUN_AK(ID)                 \
  case Op::ID:                        \
    s[i] = op_##ID<T>(s[in.a], in.k); \
    break;
#define ZS_RUN_AB(ID)                    \
  case Op::ID:                           \
    s[i] = op_##ID<T>(s[in.a], s[in.b]); \
    break;
#define ZS_RUN_ABC(ID)                            \
  case Op::ID:                                    \
    s[i] = op_##ID<T>(s[in.a], s[in.b], s[in.c]); \
    break;
#define ZS_RUN(ID, OPERANDS, ...) ZS_RUN_##OPERANDS(ID)
      ZS_OPCODES(ZS_RUN)
#undef ZS_RUN
#undef ZS_RUN_V
#undef ZS_RUN_K
#undef ZS_RUN_A
#undef ZS_RUN_AK
#undef ZS_RUN_AB
#undef ZS_RUN_ABC
    }
  }
  return s[result];
}

}  // namespace

template <class T>
T TapeProgram::eval(const T& x, const T& y, const T& z) const {
  static_assert(std::is_trivially_default_constructible_v<T>,
                "the scratch buffer relies on uninitialised slots costing nothing");
  const size_t n = code_.size();
  constexpr size_t stack_slots = stack_bytes / sizeof(T);
  if (n <= stack_slots) {
    T slots[stack_slots];
    return run(code_.data(), n, result_, slots, x, y, z);
  }
  // Large tapes: one growing buffer per thread and type, so steady state never allocates.
  thread_local std::vector<T> scratch;
  if (scratch.size() < n) scratch.resize(n);
  return run(code_.data(), n, result_, scratch.data(), x, y, z);
}

template <class T>
T Tape::eval(const T& x, const T& y, const T& z) const {
  if (!program_) return constant_as<T>(std::numeric_limits<double>::quiet_NaN());
  return program_->eval(x, y, z);
}

// The supported number types (docs/architecture.md §1).
#define ZS_INSTANTIATE(...)                                                      \
  template __VA_ARGS__ TapeProgram::eval(const __VA_ARGS__&, const __VA_ARGS__&, \
                                         const __VA_ARGS__&) const;              \
  template __VA_ARGS__ Tape::eval(const __VA_ARGS__&, const __VA_ARGS__&, const __VA_ARGS__&) const;
ZS_INSTANTIATE(float)
ZS_INSTANTIATE(double)
// long double: the high-precision reference of `zeroset stress` (app/stress_reference).
ZS_INSTANTIATE(long double)
ZS_INSTANTIATE(Dual<float, 1>)
ZS_INSTANTIATE(Dual<double, 1>)
ZS_INSTANTIATE(Dual<float, 3>)
ZS_INSTANTIATE(Dual<double, 3>)
ZS_INSTANTIATE(Interval<float>)
ZS_INSTANTIATE(Interval<double>)
ZS_INSTANTIATE(IntervalDual<float>)
ZS_INSTANTIATE(IntervalDual<double>)
// Jets for the polynomial strategies: the smallest N ≥ the tape's degree is used (roots/restrict).
ZS_INSTANTIATE(Jet<double, 2>)
ZS_INSTANTIATE(Jet<double, 4>)
ZS_INSTANTIATE(Jet<double, 6>)
ZS_INSTANTIATE(Jet<double, 8>)
ZS_INSTANTIATE(Jet<double, 12>)
ZS_INSTANTIATE(Jet<double, 16>)
#undef ZS_INSTANTIATE

}  // namespace zs::expr
