// expr: the public face of the equation compiler — text → hash-consed graph → linear SSA tape.
// A Tape is what every other module evaluates; it is immutable and safe to share across threads.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "core/error.h"
#include "math/dual.h"

namespace zs::expr {

class TapeProgram;  // defined in expr/tape.h

/// Named parameter values substituted (and constant-folded) at compile time.
using Params = std::map<std::string, double>;

/// A compiled field f(x, y, z). Cheap to copy (shared immutable program).
class Tape {
 public:
  Tape() = default;
  explicit Tape(std::shared_ptr<const TapeProgram> program);

  /// f at (x, y, z) for T in {float, double, Dual<float,N>, Dual<double,N>} with N in {1, 3}.
  /// Never throws; NaN and ±inf propagate as IEEE arithmetic gives them.
  template <class T>
  T eval(const T& x, const T& y, const T& z) const;

  /// Number of instructions.
  size_t size() const;
  /// True when f is a polynomial in x, y, z (after parameter substitution and folding).
  bool is_polynomial() const;
  /// True when f has no pole and no jump (expr::TapeProgram::continuous; every polynomial):
  /// a sign change of f along a ray then brackets a root.
  bool is_continuous() const;
  /// Total degree of the polynomial, or -1 when f is not a polynomial.
  int degree() const;
  /// The equation as parsed, fully parenthesised where precedence needs it.
  std::string to_string() const;

  const TapeProgram& program() const { return *program_; }
  bool empty() const { return program_ == nullptr; }

 private:
  std::shared_ptr<const TapeProgram> program_;
};

/// Compiles `text`. `where` is the position of the text's first character in its file (column of
/// the first character inside the quotes); errors point at file:line:(where.column + offset) and
/// carry the equation as excerpt with a caret under the offending character. Throws zs::Error.
Tape compile(const std::string& text, const SourceLoc& where, const Params& params = {});

/// Names that cannot be used as parameters: variables, constants and function names.
bool is_reserved_name(const std::string& name);

}  // namespace zs::expr
