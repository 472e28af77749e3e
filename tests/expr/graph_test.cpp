// Hash-consing, constant folding, polynomial degree and printing.
#include "expr/graph.h"

#include <gtest/gtest.h>

#include <cmath>

#include "expr/expr.h"
#include "expr/parser.h"
#include "expr/tape.h"

namespace zs::expr {
namespace {

Tape tape_of(const std::string& text, const Params& params = {}) {
  return compile(text, SourceLoc{}, params);
}

/// The same equation compiled without folding (hash-consing still on).
Tape unfolded(const std::string& text, const Params& params = {}) {
  Graph graph(Folding::off);
  const NodeId root = parse(graph, text, SourceLoc{}, params);
  return Tape(TapeProgram::lower(graph, root));
}

int count_op(const Tape& tape, Op op) {
  int n = 0;
  for (const Instruction& in : tape.program().code()) n += in.op == op;
  return n;
}

const std::string kummer =
    "(x^2 + y^2 + z^2 - mu^2)^2 - lambda*(1 - z - sqrt(2)*x)*(1 - z + sqrt(2)*x)*"
    "(1 + z + sqrt(2)*y)*(1 + z - sqrt(2)*y)";
Params kummer_params() {
  const double mu = 1.3;
  return {{"mu", mu}, {"lambda", (3 * mu * mu - 1) / (3 - mu * mu)}};
}
const std::string barth =
    "4*(phi^2*x^2 - y^2)*(phi^2*y^2 - z^2)*(phi^2*z^2 - x^2) - (1 + 2*phi)*(x^2 + y^2 + z^2 - 1)^2";

TEST(Graph, ConstantsFoldAtCreation) {
  const Tape folded = tape_of("2*3 + x");
  EXPECT_LT(folded.size(), unfolded("2*3 + x").size());
  EXPECT_EQ(folded.size(), tape_of("6 + x").size());
  EXPECT_EQ(folded.size(), 5u);  // x, y, z, 6, +
  EXPECT_EQ(folded.to_string(), "6 + x");
  EXPECT_EQ(tape_of("sqrt(4)*x").to_string(), "2*x");
  EXPECT_EQ(tape_of("sqrt(4)*x").degree(), 1);
  EXPECT_EQ(tape_of("sin(0)*x + y").to_string(), "y");  // sin(0) = 0, then x·0 = 0, then 0 + y
  EXPECT_EQ(tape_of("2^10").to_string(), "1024");
  EXPECT_EQ(tape_of("x*1 + 0 - y/1").to_string(), "x - y");
  EXPECT_EQ(tape_of("x^1 + y^0").to_string(), "x + 1");
  EXPECT_EQ(tape_of("--x").to_string(), "x");
  EXPECT_EQ(tape_of("x - -y").to_string(), "x + y");
  EXPECT_EQ(tape_of("-1*x").to_string(), "-x");
  EXPECT_EQ(tape_of("e^x").to_string(), "exp(x)");
}

TEST(Graph, IdenticalSubexpressionsShareOneNode) {
  // With or without folding, (x + y) exists once.
  EXPECT_EQ(count_op(tape_of("(x + y)*(x + y)"), Op::ADD), 1);
  EXPECT_EQ(count_op(unfolded("(x + y)*(x + y)"), Op::ADD), 1);
  EXPECT_EQ(count_op(unfolded("(x + y)*(x + y)"), Op::MUL), 1);
  // x·x, x^2 and pow(x, 2) are the same node.
  EXPECT_EQ(tape_of("x*x + x^2 + pow(x, 2)").size(), tape_of("x^2 + x^2 + x^2").size());
  EXPECT_EQ(count_op(tape_of("x*x + x^2 + pow(x, 2)"), Op::POW_INT), 1);
  // x^2 − x^2: both sides are one node, and a − a folds to 0.
  EXPECT_EQ(tape_of("x^2 - x^2").to_string(), "0");
  EXPECT_EQ(tape_of("x^2 - x^2").degree(), 0);
  // Repeated constants are shared too.
  EXPECT_EQ(count_op(tape_of("3*x + 3*y + 3*z"), Op::CONST), 1);
}

TEST(Graph, IntegerPowersBecomePowInt) {
  EXPECT_EQ(count_op(tape_of("x^3"), Op::POW_INT), 1);
  EXPECT_EQ(count_op(tape_of("pow(x, 3)"), Op::POW_INT), 1);
  EXPECT_EQ(count_op(tape_of("x^3.0"), Op::POW_INT), 1);
  EXPECT_EQ(count_op(tape_of("x^(1 + 2)"), Op::POW_INT), 1);
  EXPECT_EQ(count_op(tape_of("x^2.5"), Op::POW), 1);
  EXPECT_EQ(count_op(tape_of("x^-2"), Op::POW), 1);
  EXPECT_EQ(tape_of("(x^2)^3").to_string(), "x^6");
}

TEST(Graph, PolynomialDegree) {
  const struct {
    std::string text;
    int degree;
    Params params = {};
  } cases[] = {
      {"(x^2 + y^2 + z^2 - 1)^2", 4},
      {kummer, 4, kummer_params()},
      {barth, 6},
      {"x*y*z", 3},
      {"sin(x)", -1},
      {"1/x", -1},
      {"x/2", 1},
      {"x/(1 + 1)", 1},
      {"x^0.5", -1},
      {"(x^2)^3", 6},
      {"sqrt(2)*x^2", 2},
      {"x^2/y", -1},
      {"min(x, y)", -1},
      {"abs(x) + y", -1},
      {"-x^3 + y", 3},
      {"(x + 1)*(y - 1)", 2},
      {"pow(x, 3)", 3},
      {"2^x", -1},
      {"x^-1", -1},
      {"5", 0},
      {"pi*r^2", 0, {{"r", 2}}},
      {"x + sin(pi/6)*y^3", 3},
      {"x^2 - x^2 + y", 1},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    const Tape tape = tape_of(c.text, c.params);
    EXPECT_EQ(tape.degree(), c.degree);
    EXPECT_EQ(tape.is_polynomial(), c.degree >= 0);
  }
  // Unfolded graphs see a constant subtree as degree 0 too: x/(1+1) is still linear.
  EXPECT_EQ(unfolded("x/(1 + 1)").degree(), 1);
}

TEST(Graph, ContinuityKnowsEveryPoleAndJump) {
  // Continuous where defined: a sign change brackets a root, so the renderer skips its pole
  // test (geom/implicit). Anything that can have a pole or a jump is not.
  for (const char* text :
       {"(x^2 + y^2 + z^2 - 1)^2", "x/2", "x/(1 + 1)", "sqrt(x) - y", "abs(x) + min(y, z)",
        "sin(2*x)*cos(2*y) + sin(2*y)*cos(2*z) + sin(2*z)*cos(2*x)", "exp(x) - asin(y) + atan(z)",
        "length(x, y, z) - 1", "clamp(x, -1, 1) + max(y, z)", "smin(x, y, 0.3) - length(x, z)",
        "x^0"}) {
    SCOPED_TRACE(text);
    EXPECT_TRUE(tape_of(text).is_continuous());
  }
  for (const char* text : {"1/x", "x/y", "x^-1", "x^-2 + y", "pow(x, y)", "x^0.5", "tan(x)",
                           "log(x)", "atan2(y, x)", "floor(x)", "sign(x)", "mod(x, 1)",
                           "sin(x) + 1/(y - 0.3)"}) {
    SCOPED_TRACE(text);
    EXPECT_FALSE(tape_of(text).is_continuous());
  }
}

TEST(Graph, PrinterUsesMinimalParentheses) {
  const struct {
    const char* text;
    const char* printed;
  } cases[] = {
      {"(x^2+y^2+z^2-1)^2", "(x^2 + y^2 + z^2 - 1)^2"},
      {"-x^2", "-x^2"},
      {"(-x)^2", "(-x)^2"},
      {"x - (y - z)", "x - (y - z)"},
      {"(x - y) - z", "x - y - z"},
      {"x/(y*z)", "x/(y*z)"},
      {"(x/y)*z", "x/y*z"},
      {"-(x + y)", "-(x + y)"},
      {"2^x^y", "2^x^y"},
      {"(2^x)^y", "(2^x)^y"},
      {"x^(y + 1)", "x^(y + 1)"},
      {"x^-y", "x^-y"},
      {"x^-2", "x^-2"},
      {"(-2)^x", "(-2)^x"},
      {"sin(x)^2 + smin(x, y, 0.5)", "sin(x)^2 + smin(x, y, 0.5)"},
      {"length(x, y, z) - 1", "length(x, y, z) - 1"},
      {"clamp(x, -1, 1)", "clamp(x, -1, 1)"},
      {"x*(y + z)", "x*(y + z)"},
      {"-x*y", "-x*y"},
      {"sqrt(2)", "1.4142135623730951"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    const Tape tape = tape_of(c.text);
    EXPECT_EQ(tape.to_string(), c.printed);
    // Printing round-trips: the printed text compiles to the same text and the same values.
    const Tape again = tape_of(tape.to_string());
    EXPECT_EQ(again.to_string(), tape.to_string());
    EXPECT_EQ(again.size(), tape.size());
    for (double x : {0.7, 2.0}) {
      const double a = again.eval(x, 1.3, -0.4), b = tape.eval(x, 1.3, -0.4);
      EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << a << " vs " << b;
    }
  }
  // Parameters print as their values.
  EXPECT_EQ(tape_of("x^2 + y^2 - r^2", {{"r", 1.5}}).to_string(), "x^2 + y^2 - 2.25");
  const Tape k = tape_of(kummer, kummer_params());
  const Tape k_again = tape_of(k.to_string());
  EXPECT_EQ(k_again.to_string(), k.to_string());
  EXPECT_DOUBLE_EQ(k_again.eval(0.3, -0.2, 0.9), k.eval(0.3, -0.2, 0.9));
}

TEST(Graph, TapeLayout) {
  const Tape tape = tape_of("z*2");
  const auto& code = tape.program().code();
  ASSERT_GE(code.size(), 3u);
  EXPECT_EQ(code[0].op, Op::VAR_X);
  EXPECT_EQ(code[1].op, Op::VAR_Y);
  EXPECT_EQ(code[2].op, Op::VAR_Z);
  EXPECT_EQ(tape.program().result(), code.size() - 1);
  // Every operand refers to an earlier slot (SSA in topological order).
  const Tape k = tape_of(kummer, kummer_params());
  const auto& kcode = k.program().code();
  for (size_t i = 3; i < kcode.size(); ++i) {
    const int n = arity(kcode[i].op);
    if (n > 0) {
      EXPECT_LT(kcode[i].a, i);
    }
    if (n > 1) {
      EXPECT_LT(kcode[i].b, i);
    }
    if (n > 2) {
      EXPECT_LT(kcode[i].c, i);
    }
  }
  // Dead nodes left behind by folding are not lowered.
  EXPECT_EQ(tape_of("x*0 + y").size(), 3u);
  EXPECT_EQ(tape_of("y").program().result(), 1u);
}

TEST(Opcodes, TableDrivesFunctionLookup) {
  EXPECT_EQ(ops_called("length").size(), 2u);
  EXPECT_EQ(ops_called("pow").size(), 1u);
  EXPECT_TRUE(ops_called("x").empty());
  EXPECT_TRUE(ops_called("").empty());
  for (const OpInfo& row : op_table) {
    SCOPED_TRACE(row.id);
    EXPECT_EQ(&info(row.op), &row);
    // Every op can be printed: it has a symbol or a function name.
    EXPECT_FALSE(row.symbol.empty() && row.function.empty() && row.op != Op::CONST);
  }
}

}  // namespace
}  // namespace zs::expr
