// expr/expand: a polynomial tape multiplied out into monomials c·x^i·y^j·z^k — what POV-Ray's
// `polynomial { N, xyz(i,j,k): c }` takes (bench/vs_povray.sh), and an independent check of
// the Jet restriction (the coherent restriction's tests).
#pragma once

#include <optional>
#include <vector>

#include "expr/expr.h"

namespace zs::expr {

/// One term c·x^i·y^j·z^k.
struct Monomial {
  int i = 0, j = 0, k = 0;
  double c = 0;
};

/// The monomials of f with nonzero coefficients, by descending total degree and then
/// lexicographically by (i, j, k) descending; nothing when f is not a polynomial. Computed in
/// double on a dense (degree+1)³ array, so the cost is O(tape · degree⁶) — fine for a catalogue
/// surface (degree ≤ 16), not for a hot loop.
std::optional<std::vector<Monomial>> expand_polynomial(const Tape& field);

}  // namespace zs::expr
