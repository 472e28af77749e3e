// The batched interpreter against the scalar one, lane by lane: every opcode on random points
// with NaN, ±inf, ±0 and subnormal lanes, the catalogue's equations, both instruction sets, float
// and double, 4, 8 and 16 lanes. Equal means the same bits, except that two NaNs are equal
// whatever their payloads (which operand's payload survives an add depends on operand order;
// nothing in zeroset reads a payload).
#include "expr/batch_eval.h"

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

template <class T>
bool same(T a, T b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  using Bits = std::conditional_t<sizeof(T) == 8, uint64_t, uint32_t>;
  return std::bit_cast<Bits>(a) == std::bit_cast<Bits>(b);  // tells +0 from −0
}

/// Runs `program` batched on every (isa, lane-block) over the inputs and compares each lane with
/// the scalar interpreter. Returns the number of mismatching lanes (reported once each).
template <class T, int N>
int mismatches(const TapeProgram& program, const std::vector<T>& x, const std::vector<T>& y,
               const std::vector<T>& z, const std::string& what) {
  int bad = 0;
  for (BatchIsa isa : {BatchIsa::sse2, BatchIsa::avx2}) {
    if (isa == BatchIsa::avx2 && best_batch_isa() != BatchIsa::avx2) continue;
    for (size_t i = 0; i + N <= x.size(); i += N) {
      T out[N];
      eval_batch<T, N>(isa, program, &x[i], &y[i], &z[i], out);
      for (int l = 0; l < N; ++l) {
        const T want = program.eval<T>(x[i + l], y[i + l], z[i + l]);
        if (!same(out[l], want) && ++bad <= 5)
          ADD_FAILURE() << what << " [" << to_string(isa) << ", " << N << " lanes of "
                        << (sizeof(T) == 8 ? "double" : "float") << "] at (" << x[i + l] << ", "
                        << y[i + l] << ", " << z[i + l] << "): batched " << out[l] << ", scalar "
                        << want;
      }
    }
  }
  return bad;
}

template <class T>
void check_every_width(const TapeProgram& program, const std::string& what, uint64_t seed) {
  const size_t count = 16 * 64;
  const std::vector<T> x = lane_inputs<T>(count, seed), y = lane_inputs<T>(count, seed + 1),
                       z = lane_inputs<T>(count, seed + 2);
  EXPECT_EQ((mismatches<T, 4>(program, x, y, z, what)), 0);
  EXPECT_EQ((mismatches<T, 8>(program, x, y, z, what)), 0);
  EXPECT_EQ((mismatches<T, 16>(program, x, y, z, what)), 0);
}

/// slot 3 = op(x, y, z, k): the op alone, straight from the table (no parser, no folding).
TapeProgram single_op(Op op, double k) {
  std::vector<Instruction> code(3);
  code[0].op = Op::VAR_X;
  code[1].op = Op::VAR_Y;
  code[2].op = Op::VAR_Z;
  Instruction in;
  in.op = op;
  const int n = arity(op);
  in.a = n >= 1 ? 0 : 0;
  in.b = n >= 2 ? 1 : 0;
  in.c = n >= 3 ? 2 : 0;
  in.k = k;
  code.push_back(in);
  return TapeProgram(std::move(code), 3, -1, std::string(info(op).id));
}

TEST(BatchEval, EveryOpcodeMatchesTheScalarInterpreterLaneForLane) {
  int covered = 0;
  for (const OpInfo& row : op_table) {
    // Variables live in slots 0..2 only (both interpreters fill those before the loop); every
    // program here reads them.
    if (row.operands == Operands::V) continue;
    std::vector<double> ks = {0};
    if (row.operands == Operands::K) ks = {0, -2.5, 1e300, std::numeric_limits<double>::infinity()};
    if (row.operands == Operands::AK) ks = {2, 3, 0, 1, -1, -2, -3, 4, 5, 8, 12, 13, -7};
    for (double k : ks) {
      const TapeProgram program = single_op(row.op, k);
      const std::string what = std::string(row.id) + " k=" + std::to_string(k);
      check_every_width<double>(program, what, 10 + covered);
      check_every_width<float>(program, what, 20 + covered);
      ++covered;
    }
  }
  EXPECT_GE(covered, op_count - 3);
}

TEST(BatchEval, SminSelectsPerLaneOnTheSignOfK) {
  // op_SMIN branches on k > 0 (k ≤ 0 and NaN k: plain min); the batch computes both sides and
  // selects, so lanes with k of either sign must meet in one block.
  const TapeProgram program = single_op(Op::SMIN, 0);
  const double x[8] = {0.3, 0.3, -1, 2, 0.1, 5, 0.25, 0};
  const double y[8] = {0.4, 0.4, -1.2, 1, 0.1, -5, -0.25, 0};
  const double k[8] = {0.5, -0.5, 1, 0, std::numeric_limits<double>::quiet_NaN(), 20, 1e-300, 1};
  double out[8];
  eval_batch<double, 8>(program, x, y, k, out);
  for (int l = 0; l < 8; ++l) EXPECT_TRUE(same(out[l], program.eval(x[l], y[l], k[l]))) << l;
  // Independent of the interpreter: within k the blend is min − h²k/4 with h = (k − |a − b|)/k.
  const double h = (0.5 - 0.1) / 0.5;
  EXPECT_DOUBLE_EQ(out[0], 0.3 - h * h * 0.5 / 4);
  EXPECT_EQ(out[1], 0.3);
  EXPECT_EQ(out[3], 1.0);
}

TEST(BatchEval, CatalogueEquationsMatchTheScalarInterpreter) {
  int compiled = 0, non_polynomial = 0;
  for (const CatalogueEquation& e : catalogue_equations()) {
    SCOPED_TRACE(e.name);
    Tape tape;
    try {
      tape = compile(e.text, SourceLoc{}, e.params);
    } catch (const Error&) {
      continue;  // a parameter this reader did not pick up (the scene tests cover the file)
    }
    ++compiled;
    non_polynomial += !tape.is_polynomial();
    check_every_width<double>(tape.program(), e.name, 100 + compiled);
    check_every_width<float>(tape.program(), e.name, 200 + compiled);
  }
  EXPECT_GE(compiled, 30);
  EXPECT_GE(non_polynomial, 4);  // gyroid, schwarz_p, capsule, rounded_box, smooth_union …
}

TEST(BatchEval, LargeTapesUseTheHeapFallback) {
  // ~3000 instructions: beyond the stack buffer at every width.
  std::string text = "0";
  for (int k = 1; k <= 1000; ++k) text += " + sin(" + std::to_string(k) + "*x)*y";
  const Tape tape = compile(text, SourceLoc{});
  ASSERT_GT(tape.size(), 2000u);
  for (int repeat = 0; repeat < 2; ++repeat) {
    check_every_width<double>(tape.program(), "sum of sines", 7);
    check_every_width<float>(tape.program(), "sum of sines", 8);
  }
}

TEST(BatchEval, AnEmptyTapeIsNaNInEveryLane) {
  const double p[4] = {1, 2, 3, 4};
  double out[4] = {};
  eval_batch<double, 4>(Tape(), p, p, p, out);
  for (double v : out) EXPECT_TRUE(std::isnan(v));
}

TEST(BatchEval, ValuesAreTheFieldsValues) {
  // Independent of either interpreter: the unit sphere's field at points of known radius.
  const Tape sphere = compile("x^2 + y^2 + z^2 - 1", SourceLoc{});
  const double x[8] = {0, 1, 0, 0, 3, 0.6, -2, 0.5};
  const double y[8] = {0, 0, 2, 0, 4, 0.8, 0, 0.5};
  const double z[8] = {0, 0, 0, -1, 0, 0, 0, 0.5};
  const double want[8] = {-1, 0, 3, 0, 24, 0, 3, -0.25};
  double out[8];
  eval_batch<double, 8>(sphere, x, y, z, out);
  for (int l = 0; l < 8; ++l) EXPECT_NEAR(out[l], want[l], 1e-15) << l;
}

}  // namespace
}  // namespace zs::expr
