// The equation compiler's limits (docs/scene-format.md "Limits"): text length, nesting depth and
// tree height give a located error instead of a stack overflow, and stay clear of real equations.
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "expr/expr.h"

namespace zs::expr {
namespace {

/// head, then `s` n times, then tail.
std::string repeat(const std::string& head, const std::string& s, int n, const std::string& tail) {
  std::string out = head;
  for (int i = 0; i < n; ++i) out.append(s);
  out.append(tail);
  return out;
}

/// The error compile() throws for `text`, with its column.
Error error_of(const std::string& text) {
  try {
    compile(text, SourceLoc{"f.toml", 3, 13});
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error for a text of " << text.size() << " characters";
  return Error(SourceLoc{}, "");
}

TEST(ParserLimits, PowerChainDeeperThanTheLimitIsAnErrorNotAStackOverflow) {
  // Before the fix, x^x^…^x recursed once per '^' without a depth check (a segfault at 20000).
  const Error e = error_of(repeat("", "x^", 20000, "x"));
  EXPECT_NE(e.message().find("nests deeper than 256 levels"), std::string::npos) << e.message();
  // The 257th '^' is at offset 2·256 + 1, column 13 + 513.
  EXPECT_EQ(e.loc().column, 13 + 513);
  EXPECT_NO_THROW(compile(repeat("", "x^", 200, "1"), SourceLoc{}));
}

TEST(ParserLimits, LongChainsOfOperatorsAreBoundedByTreeHeight) {
  // "x + x^2 + x^2 + …": a left-deep tree one level per '+'; printing it recursed (segfault).
  const Error e = error_of(repeat("x", "+x^2", 5000, ""));
  EXPECT_NE(e.message().find("more than 1024 operations deep"), std::string::npos) << e.message();
  // The k-th '+' (offset 1 + 4(k − 1)) makes height k + 1: the 1024th is refused.
  EXPECT_EQ(e.loc().column, 13 + 1 + 4 * 1023);
  // A long real polynomial (1000 terms, a dense degree-16 one has 969) is fine, and prints —
  // also under ASan, whose frames are larger (4000 terms overflowed the stack there).
  std::string poly = "x";
  for (int i = 1; i < 1000; ++i)
    poly.append("+").append(std::to_string(i)).append("*y^").append(std::to_string(i % 7));
  EXPECT_FALSE(compile(poly, SourceLoc{}).to_string().empty());
}

TEST(ParserLimits, TextAboveTheLengthLimitIsRefusedAtItsStart) {
  const Error e = error_of(repeat("x", " ", 70000, ""));
  EXPECT_EQ(e.message(), "equation is 70001 characters long, above the limit of 65536");
  EXPECT_EQ(e.loc().line, 3);
  EXPECT_EQ(e.loc().column, 13);
  EXPECT_TRUE(e.excerpt().empty());  // a 70000-character line is not printed
  EXPECT_NO_THROW(compile(repeat("x", " ", 65000, ""), SourceLoc{}));
}

}  // namespace
}  // namespace zs::expr
