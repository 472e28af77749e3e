// expr/tape: the compiled program every evaluator runs — linear SSA, one slot per instruction.
// Owns the instruction layout, the graph → tape lowering, and the interpreter eval<T>.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "expr/graph.h"
#include "expr/opcodes.h"

namespace zs::expr {

/// slot[i] = op(slot[a], slot[b], slot[c], k). Unused operand fields are 0 (a valid slot), so
/// an interpreter may read them unconditionally.
struct Instruction {
  Op op = Op::CONST;
  uint32_t a = 0, b = 0, c = 0;
  double k = 0;  ///< CONST value, POW_INT exponent
};

/// An immutable tape: x, y, z are instructions 0, 1, 2, the rest follow in topological order.
class TapeProgram {
 public:
  /// A program from its parts; `lower` is the usual way to make one.
  TapeProgram(std::vector<Instruction> code, uint32_t result, int degree, std::string text);

  /// The reachable part of `graph` under `root`, lowered to a tape.
  static std::shared_ptr<const TapeProgram> lower(const Graph& graph, NodeId root);

  /// f(x, y, z). Defined in eval.cpp for float, double, Dual<float|double, 1|3>.
  template <class T>
  T eval(const T& x, const T& y, const T& z) const;

  /// The instructions, x, y, z first.
  const std::vector<Instruction>& code() const { return code_; }
  /// The slot holding f: the last instruction, except when f is x, y or z itself.
  uint32_t result() const { return result_; }
  /// Total degree, −1 when not a polynomial.
  int degree() const { return degree_; }
  /// The printed equation.
  const std::string& text() const { return text_; }
  /// Instructions that still call libm lane by lane in a batched evaluation (pow, atan2: no
  /// vector version in Highway 1.0.3; expr/batch_eval runs sin … log on Highway's vector math,
  /// and a sin and cos pair on its own kernel).
  size_t libm_calls() const { return libm_calls_; }
  /// Whether every instruction is continuous wherever it is defined: no division but by a
  /// constant, no negative or varying power, no tan, log, atan2, floor, sign or mod. Such an f
  /// has no pole, so a sign change along a ray brackets a root (no pole test needed there).
  bool continuous() const { return continuous_; }
  /// Per instruction, the other half of a pair sin(a), cos(a) of the same operand slot: the COS
  /// instruction's index for the SIN and the SIN's for the COS, 0 for every other instruction
  /// (and for a second sin or cos of an operand already paired). The batched interpreter computes
  /// a pair's two values from one reduction (expr/batch_eval), at the earlier of the two; in
  /// SSA the later one's slot is written by nothing else.
  const std::vector<uint32_t>& sincos_partners() const { return sincos_partners_; }
  /// A number no program made by another construction has: programs of the same id hold the
  /// same instructions (copies share it), so what is derived from a program's instructions can
  /// be kept by id (expr::BatchFrame::bind) even where another program reuses its address.
  uint64_t id() const { return id_; }

 private:
  bool continuous_op(const Instruction& in) const;

  std::vector<Instruction> code_;
  uint32_t result_;
  int degree_;
  std::string text_;
  size_t libm_calls_ = 0;
  bool continuous_ = true;
  std::vector<uint32_t> sincos_partners_;
  uint64_t id_;
};

}  // namespace zs::expr
