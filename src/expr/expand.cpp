#include "expr/expand.h"

#include <algorithm>
#include <cmath>

#include "expr/tape.h"

namespace zs::expr {
namespace {

/// A dense trivariate polynomial of total degree ≤ n: c[(i·(n+1) + j)·(n+1) + k].
class Dense {
 public:
  explicit Dense(int n) : n_(n), c_(static_cast<size_t>((n + 1) * (n + 1) * (n + 1)), 0.0) {}
  double& at(int i, int j, int k) {
    return c_[static_cast<size_t>((i * (n_ + 1) + j) * (n_ + 1) + k)];
  }
  double at(int i, int j, int k) const {
    return c_[static_cast<size_t>((i * (n_ + 1) + j) * (n_ + 1) + k)];
  }
  Dense plus(const Dense& o, double sign) const {
    Dense r = *this;
    for (size_t m = 0; m < c_.size(); ++m) r.c_[m] += sign * o.c_[m];
    return r;
  }
  Dense scaled(double s) const {
    Dense r = *this;
    for (double& v : r.c_) v *= s;
    return r;
  }
  /// The product truncated at total degree n (the tape's degree bounds every intermediate
  /// that reaches the result, so nothing that matters is cut).
  Dense times(const Dense& o) const {
    Dense r(n_);
    for (int i = 0; i <= n_; ++i)
      for (int j = 0; i + j <= n_; ++j)
        for (int k = 0; i + j + k <= n_; ++k) {
          const double a = at(i, j, k);
          if (a == 0) continue;
          for (int p = 0; i + j + k + p <= n_; ++p)
            for (int q = 0; i + j + k + p + q <= n_; ++q)
              for (int s = 0; i + j + k + p + q + s <= n_; ++s) {
                const double b = o.at(p, q, s);
                if (b != 0) r.at(i + p, j + q, k + s) += a * b;
              }
        }
    return r;
  }
  int n() const { return n_; }

 private:
  int n_;
  std::vector<double> c_;
};

}  // namespace

std::optional<std::vector<Monomial>> expand_polynomial(const Tape& field) {
  if (field.empty() || !field.is_polynomial()) return std::nullopt;
  const int n = std::max(field.degree(), 1);
  const auto& code = field.program().code();
  std::vector<Dense> slot;
  slot.reserve(code.size());
  for (const Instruction& in : code) {
    Dense d(n);
    switch (in.op) {
      case Op::CONST: d.at(0, 0, 0) = in.k; break;
      case Op::VAR_X: d.at(1, 0, 0) = 1; break;
      case Op::VAR_Y: d.at(0, 1, 0) = 1; break;
      case Op::VAR_Z: d.at(0, 0, 1) = 1; break;
      case Op::NEG: d = slot[in.a].scaled(-1); break;
      case Op::ADD: d = slot[in.a].plus(slot[in.b], 1); break;
      case Op::SUB: d = slot[in.a].plus(slot[in.b], -1); break;
      case Op::MUL: d = slot[in.a].times(slot[in.b]); break;
      case Op::DIV: {
        // A polynomial divides only by a constant (the degree rule), folded or not.
        const double divisor = slot[in.b].at(0, 0, 0);
        d = slot[in.a].scaled(1 / divisor);
        break;
      }
      case Op::POW_INT: {
        d.at(0, 0, 0) = 1;
        for (int e = 0; e < static_cast<int>(in.k); ++e) d = d.times(slot[in.a]);
        break;
      }
      default:
        // An op outside the polynomial rules can sit in the tape only where it does not reach
        // the result (the degree says the result is a polynomial); leave its slot zero.
        break;
    }
    slot.push_back(std::move(d));
  }
  const Dense& f = slot[field.program().result()];
  std::vector<Monomial> terms;
  for (int total = n; total >= 0; --total)
    for (int i = total; i >= 0; --i)
      for (int j = total - i; j >= 0; --j) {
        const int k = total - i - j;
        const double c = f.at(i, j, k);
        if (c != 0) terms.push_back({i, j, k, c});
      }
  return terms;
}

}  // namespace zs::expr
