// The batched gradient interpreter against the scalar Dual<double,3> one, lane by lane: every
// opcode on random points with NaN, ±inf, ±0 and subnormal lanes, the catalogue's equations, both
// instruction sets, 4 and 8 lanes. Equal means the same bits in the value and all three partials,
// except that two NaNs are equal whatever their payloads (as in batch_eval_test.cpp).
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
  for (BatchIsa isa : {BatchIsa::sse2, BatchIsa::avx2}) {
    if (isa == BatchIsa::avx2 && best_batch_isa() != BatchIsa::avx2) continue;
    for (size_t i = 0; i + N <= x.size(); i += N) {
      D out[N];
      eval_batch_gradient<N>(isa, program, &x[i], &y[i], &z[i], out);
      for (int l = 0; l < N; ++l) {
        const D want = scalar(program, x[i + l], y[i + l], z[i + l]);
        if (!same(out[l], want) && ++bad <= 5)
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

TEST(BatchGradient, EveryOpcodeMatchesTheScalarDualInterpreterLaneForLane) {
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

TEST(BatchGradient, CatalogueEquationsMatchTheScalarDualInterpreter) {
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
