// A test that needs a tool or a data file it cannot find skips, saying what is missing — unless
// ZS_NO_SKIPS=1 is set (`scripts/test --no-skips`, which .ci/run uses), when the absence is a
// failure: CI must show that such tests ran, not that they passed by not running.
#pragma once

#include <cstdlib>
#include <cstring>
#include <string>

#include <gtest/gtest.h>

namespace zs::test {

/// Whether skips for absent tools and files are failures (ZS_NO_SKIPS=1).
inline bool no_skips() {
  const char* v = std::getenv("ZS_NO_SKIPS");
  return v && std::strcmp(v, "1") == 0;
}

}  // namespace zs::test

/// Skips the test with `message` (a std::string) — or, under ZS_NO_SKIPS=1, fails it:
///   if (chromium.empty()) ZS_SKIP_OR_FAIL("chromium is not installed");
#define ZS_SKIP_OR_FAIL(message)                                                          \
  do {                                                                                    \
    const std::string zs_why_ = (message);                                                \
    if (::zs::test::no_skips()) GTEST_FAIL() << zs_why_ << " (ZS_NO_SKIPS=1: not a skip)"; \
    GTEST_SKIP() << zs_why_;                                                              \
  } while (0)
