// core/error: the excerpt under a message is a window of at most kMaxExcerptWidth characters
// around the column, with the caret under the same character as in the whole line.
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"

namespace zs {
namespace {

/// The excerpt line and the caret line of a report.
std::pair<std::string, std::string> excerpt_lines(const std::string& report) {
  const size_t a = report.find('\n'), b = report.find('\n', a + 1);
  return {report.substr(a + 5, b - a - 5), report.substr(b + 5)};
}

TEST(ErrorExcerpt, AMegabyteLineShowsAWindowAroundTheColumn) {
  std::string line(1 << 20, 'x');
  const int column = 500000;
  line[column - 1] = '@';
  const std::string report = Error(SourceLoc{"f.toml", 3, column}, "bad").with_excerpt(line, column).report();
  EXPECT_LT(report.size(), 2 * kMaxExcerptWidth + 100);
  const auto [shown, caret] = excerpt_lines(report);
  // "…" (three bytes, one column) opens the cut line; the caret stands under the '@'.
  ASSERT_EQ(shown.rfind("…", 0), 0u);
  const size_t at = caret.find('^');
  EXPECT_EQ(shown.substr(at - 1 + 3, 1), "@") << shown << "\n" << caret;
}

TEST(ErrorExcerpt, AShortLineIsShownWhole) {
  const std::string report = Error(SourceLoc{"f.toml", 1, 5}, "bad").with_excerpt("abcdéfgh", 6).report();
  const auto [shown, caret] = excerpt_lines(report);
  EXPECT_EQ(shown, "abcdéfgh");
  EXPECT_EQ(caret, "     ^");
}

TEST(ErrorExcerpt, TheStartAndEndOfALongLineAreShownUncut) {
  const std::string line = "[" + std::string(1000, 'a') + "]";
  const auto [head, head_caret] = excerpt_lines(Error(SourceLoc{"f", 1, 1}, "m").with_excerpt(line, 1).report());
  EXPECT_EQ(head.substr(0, 2), "[a");
  EXPECT_EQ(head_caret, "^");
  const auto [tail, tail_caret] =
      excerpt_lines(Error(SourceLoc{"f", 1, 1002}, "m").with_excerpt(line, 1002).report());
  EXPECT_EQ(tail.substr(tail.size() - 2), "a]");
  EXPECT_EQ(tail_caret.size(), 1 + kMaxExcerptWidth);  // "…" then the window, caret on its last
}

}  // namespace
}  // namespace zs
