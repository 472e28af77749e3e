// The batched gradient interpreter against the scalar Dual<double,3> one, lane by lane: every
// opcode on random points with NaN, ±inf, ±0 and subnormal lanes, the catalogue's equations, every
// Highway target this CPU runs, 4 and 8 lanes. The tolerances (expr/batch_gradient.cpp says why):
//   - NaN, ±inf and the sign of zeros in each of the value and the three partials exactly where
//     the scalar has them;
//   - every op but the vector transcendentals: the same bits (two NaNs equal whatever their
//     payloads), and so every tape without those ops (all the catalogue's polynomials);
//   - SIN … LOG: the value within math_ulp(op) ulp of long double (batch_eval_test.cpp), each
//     partial within 2·math_ulp(op) + 2 ulp of the scalar's (a.d·slope, the slope itself a
//     vector transcendental, or 1 + tan²);
//   - catalogue tapes with those ops (gyroid, schwarz_p): each component within 64 ε·S of the
//     scalar, S the largest |value| or |partial| of any finite slot of the scalar run (the terms
//     whose rounding the tape sums).
#include "expr/batch_gradient.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "expr/expr.h"
#include "expr/tape.h"

#include "batch_fixtures.h"

namespace zs::expr {
namespace {

using D = Dual<double, 3>;

bool same(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b);  // tells +0 from −0
}
bool same(const D& a, const D& b) {
  return same(a.v, b.v) && same(a.d[0], b.d[0]) && same(a.d[1], b.d[1]) && same(a.d[2], b.d[2]);
}
bool same_specials(double got, double want) {
  if (std::isnan(want) || std::isnan(got)) return std::isnan(want) && std::isnan(got);
  if (std::isinf(want) || std::isinf(got)) return got == want;
  if (want == 0 && got == 0) return std::signbit(want) == std::signbit(got);
  return true;
}
long double ulp(long double v) {
  const double a = static_cast<double>(std::fabs(v));
  if (!(a >= std::numeric_limits<double>::min())) return std::numeric_limits<double>::denorm_min();
  return std::nextafter(a, std::numeric_limits<double>::infinity()) - a;
}
/// batch_eval_test.cpp's stated ulp of the vector transcendentals (0: an exact op).
int math_ulp(Op op) {
  switch (op) {
    case Op::SIN: case Op::COS: case Op::ASIN: case Op::ATAN: return 3;
    case Op::TAN: return 5;
    case Op::ACOS: case Op::EXP: case Op::LOG: return 2;
    default: return 0;
  }
}
bool has_vector_math(const TapeProgram& program) {
  for (const Instruction& in : program.code())
    if (math_ulp(in.op)) return true;
  return false;
}
/// Every slot of the scalar Dual run at (x, y, z).
std::vector<D> scalar_slots(const TapeProgram& program, double x, double y, double z) {
  const std::vector<Instruction>& code = program.code();
  std::vector<D> s(code.size());
  s[0] = D::variable(x, 0), s[1] = D::variable(y, 1), s[2] = D::variable(z, 2);
  for (size_t i = 3; i < code.size(); ++i)
    s[i] = apply<D>(code[i].op, s[code[i].a], s[code[i].b], s[code[i].c], code[i].k);
  return s;
}
/// One lane of a program whose result is one op on exact operand slots (single_op, composed_op).
bool op_ok(const TapeProgram& program, const D& got, const D& want, double x, double y, double z) {
  for (int j = 0; j < 4; ++j)
    if (!same_specials(j ? got.d[j - 1] : got.v, j ? want.d[j - 1] : want.v)) return false;
  const Instruction& in = program.code()[program.result()];
  const int bound = math_ulp(in.op);
  if (!bound) return same(got, want);
  if (std::isfinite(want.v)) {
    const long double a = scalar_slots(program, x, y, z)[in.a].v;
    const long double ref = apply<long double>(in.op, a, a, a, 0.0);
    if (!(std::fabs(got.v - ref) <= bound * ulp(ref))) return false;
  }
  for (int i = 0; i < 3; ++i)
    if (std::isfinite(want.d[i]) &&
        !(std::fabs(static_cast<long double>(got.d[i]) - want.d[i]) <= (2 * bound + 2) * ulp(want.d[i])))
      return false;
  return true;
}
/// The largest |value| or |partial| of a finite slot in the scalar run at (x, y, z).
long double slot_scale(const TapeProgram& program, double x, double y, double z) {
  long double m = 0;
  for (const D& slot : scalar_slots(program, x, y, z))
    for (double c : {slot.v, slot.d[0], slot.d[1], slot.d[2]})
      if (std::isfinite(c)) m = std::max<long double>(m, std::fabs(c));
  return m;
}
std::string show(const D& a) {
  // Appends, not "(" + …: GCC 12 warns falsely (-Wrestrict) on a literal + std::string chain.
  std::string s = "(";
  s += std::to_string(a.v);
  s += "; ";
  s += std::to_string(a.d[0]);
  s += ", ";
  s += std::to_string(a.d[1]);
  s += ", ";
  s += std::to_string(a.d[2]);
  s += ")";
  return s;
}

D scalar(const TapeProgram& program, double x, double y, double z) {
  return program.eval<D>(D::variable(x, 0), D::variable(y, 1), D::variable(z, 2));
}

template <int N>
int mismatches(const TapeProgram& program, const std::vector<double>& x,
               const std::vector<double>& y, const std::vector<double>& z,
               const std::string& what) {
  int bad = 0;
  const bool single = program.result() == program.code().size() - 1 && program.code().size() <= 7;
  const bool inexact = has_vector_math(program);
  for (BatchIsa isa : batch_isas()) {
    for (size_t i = 0; i + N <= x.size(); i += N) {
      D out[N];
      eval_batch_gradient<N>(isa, program, &x[i], &y[i], &z[i], out);
      for (int l = 0; l < N; ++l) {
        const D want = scalar(program, x[i + l], y[i + l], z[i + l]);
        bool ok;
        if (single) {
          ok = op_ok(program, out[l], want, x[i + l], y[i + l], z[i + l]);
        } else if (!inexact) {
          ok = same(out[l], want);
        } else {
          const long double tolerance =
              64 * std::numeric_limits<double>::epsilon() * slot_scale(program, x[i + l], y[i + l], z[i + l]);
          ok = true;
          for (int j = 0; j < 4; ++j) {
            const double g = j ? out[l].d[j - 1] : out[l].v, w = j ? want.d[j - 1] : want.v;
            ok = ok && same_specials(g, w) &&
                 (!std::isfinite(w) || std::fabs(static_cast<long double>(g) - w) <= tolerance);
          }
        }
        if (!ok && ++bad <= 5)
          ADD_FAILURE() << what << " [" << to_string(isa) << ", " << N << " lanes] at ("
                        << x[i + l] << ", " << y[i + l] << ", " << z[i + l] << "): batched "
                        << show(out[l]) << ", scalar " << show(want);
      }
    }
  }
  return bad;
}

void check_both_widths(const TapeProgram& program, const std::string& what, uint64_t seed) {
  const size_t count = 8 * 96;
  const std::vector<double> x = lane_inputs<double>(count, seed),
                            y = lane_inputs<double>(count, seed + 1),
                            z = lane_inputs<double>(count, seed + 2);
  EXPECT_EQ(mismatches<4>(program, x, y, z, what), 0);
  EXPECT_EQ(mismatches<8>(program, x, y, z, what), 0);
}

/// slot 3 = op(x, y, z, k) straight from the table.
TapeProgram single_op(Op op, double k) {
  std::vector<Instruction> code(3);
  code[0].op = Op::VAR_X;
  code[1].op = Op::VAR_Y;
  code[2].op = Op::VAR_Z;
  Instruction in;
  in.op = op;
  const int n = arity(op);
  in.b = n >= 2 ? 1 : 0;
  in.c = n >= 3 ? 2 : 0;
  in.k = k;
  code.push_back(in);
  return TapeProgram(std::move(code), 3, -1, std::string(info(op).id));
}

/// slot 6 = op(p, q, r) where p, q, r are x·y, y − z, z/x: operands whose three partials are all
/// non-trivial (the single-op programs see unit seeds, where d·slope is only slope or 0).
TapeProgram composed_op(Op op, double k) {
  std::vector<Instruction> code(3);
  code[0].op = Op::VAR_X;
  code[1].op = Op::VAR_Y;
  code[2].op = Op::VAR_Z;
  code.push_back({Op::MUL, 0, 1, 0, 0});
  code.push_back({Op::SUB, 1, 2, 0, 0});
  code.push_back({Op::DIV, 2, 0, 0, 0});
  Instruction in;
  in.op = op;
  const int n = arity(op);
  in.a = 3;
  in.b = n >= 2 ? 4 : 0;
  in.c = n >= 3 ? 5 : 0;
  in.k = k;
  code.push_back(in);
  return TapeProgram(std::move(code), 6, -1, std::string(info(op).id) + " of composites");
}

TEST(BatchGradient, EveryOpcodeIsWithinItsToleranceOfTheScalarDualInterpreter) {
  int covered = 0;
  for (const OpInfo& row : op_table) {
    if (row.operands == Operands::V) continue;  // slots 0..2 of every program
    std::vector<double> ks = {0};
    if (row.operands == Operands::K) ks = {0, -0.0, -2.5, 1e300, std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    if (row.operands == Operands::AK) ks = {2, 3, 0, 1, -1, -2, -3, 4, 5, 8, 12, 13, -7};
    for (double k : ks) {
      const std::string what = std::string(row.id) + " k=" + std::to_string(k);
      check_both_widths(single_op(row.op, k), what, 10 + covered);
      if (row.operands != Operands::K)
        check_both_widths(composed_op(row.op, k), what + " (composed)", 500 + covered);
      ++covered;
    }
  }
  EXPECT_GE(covered, op_count - 3);
}

TEST(BatchGradient, SminSelectsPerLaneOnTheSignOfK) {
  const TapeProgram program = single_op(Op::SMIN, 0);
  const double x[8] = {0.3, 0.3, -1, 2, 0.1, 5, 0.25, 0};
  const double y[8] = {0.4, 0.4, -1.2, 1, 0.1, -5, -0.25, 0};
  const double k[8] = {0.5, -0.5, 1, 0, std::numeric_limits<double>::quiet_NaN(), 20, 1e-300, 1};
  D out[8];
  eval_batch_gradient<8>(program, x, y, k, out);
  for (int l = 0; l < 8; ++l) EXPECT_TRUE(same(out[l], scalar(program, x[l], y[l], k[l]))) << l;
  // Independent of the interpreter: smin = a − h²k/4, h = (k − (b − a))/k, for a < b within k,
  // so ∂/∂a = 1 − (h/2)·(∂h/∂a)·k = 1 − h/2, ∂/∂b = h/2.
  const double h = (0.5 - 0.1) / 0.5;
  EXPECT_DOUBLE_EQ(out[0].v, 0.3 - h * h * 0.5 / 4);
  EXPECT_DOUBLE_EQ(out[0].d[0], 1 - h / 2);
  EXPECT_DOUBLE_EQ(out[0].d[1], h / 2);
  EXPECT_EQ(out[1].v, 0.3);  // k ≤ 0: plain min, the gradient of x
  EXPECT_EQ(out[1].d[0], 1.0);
  EXPECT_EQ(out[1].d[1], 0.0);
}

TEST(BatchGradient, CatalogueEquationsAreWithinTheirToleranceOfTheScalarDualInterpreter) {
  int compiled = 0;
  for (const CatalogueEquation& e : catalogue_equations()) {
    SCOPED_TRACE(e.name);
    Tape tape;
    try {
      tape = compile(e.text, SourceLoc{}, e.params);
    } catch (const Error&) {
      continue;
    }
    ++compiled;
    check_both_widths(tape.program(), e.name, 300 + compiled);
  }
  EXPECT_GE(compiled, 30);
}

TEST(BatchGradient, LargeTapesUseTheHeapFallback) {
  std::string text = "0";
  for (int k = 1; k <= 200; ++k) text += " + (" + std::to_string(k) + "*x - y)^2*z";
  const Tape tape = compile(text, SourceLoc{});
  ASSERT_GT(tape.size(), 256u);  // beyond the stack buffer at 4 and 8 lanes
  for (int repeat = 0; repeat < 2; ++repeat) check_both_widths(tape.program(), "long sum", 7);
}

TEST(BatchGradient, AnEmptyTapeIsTheConstantNaN) {
  const double p[4] = {1, 2, 3, 4};
  D out[4];
  eval_batch_gradient<4>(Tape(), p, p, p, out);
  for (const D& g : out) {
    EXPECT_TRUE(std::isnan(g.v));
    EXPECT_EQ(g.d[0], 0.0);
  }
}

TEST(BatchGradient, GradientsAreTheFieldsGradients) {
  // Independent of either interpreter: ∇(x² + y² + z² − 1) = 2p, and ∇(x·y·z) = (yz, xz, xy).
  const Tape sphere = compile("x^2 + y^2 + z^2 - 1", SourceLoc{});
  const Tape product = compile("x*y*z", SourceLoc{});
  const double x[8] = {0, 1, 0, 0, 3, 0.6, -2, 0.5};
  const double y[8] = {0, 0, 2, 0, 4, 0.8, 0, 0.5};
  const double z[8] = {0, 0, 0, -1, 0, 0, 0.25, 0.5};
  D s[8], p[8];
  eval_batch_gradient<8>(sphere, x, y, z, s);
  eval_batch_gradient<8>(product, x, y, z, p);
  for (int l = 0; l < 8; ++l) {
    EXPECT_NEAR(s[l].v, x[l] * x[l] + y[l] * y[l] + z[l] * z[l] - 1, 1e-15) << l;
    EXPECT_EQ(s[l].d[0], 2 * x[l]) << l;
    EXPECT_EQ(s[l].d[1], 2 * y[l]) << l;
    EXPECT_EQ(s[l].d[2], 2 * z[l]) << l;
    EXPECT_EQ(p[l].d[0], y[l] * z[l]) << l;
    EXPECT_EQ(p[l].d[1], x[l] * z[l]) << l;
    EXPECT_EQ(p[l].d[2], x[l] * y[l]) << l;
  }
}

}  // namespace
}  // namespace zs::expr
