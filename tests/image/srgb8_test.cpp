// image/srgb8: the table gives the code of the definition (clamp, sRGB OETF, round) for every
// float; checked exhaustively around each of the 255 code boundaries and on a sample of [0, 1].
#include "image/srgb8.h"

#include <bit>
#include <cmath>
#include <algorithm>
#include <cstdint>
#include <limits>

#include <gtest/gtest.h>

namespace zs {
namespace {

TEST(Srgb8, DefinitionAtKnownValues) {
  // Independent of srgb_encode: IEC 61966-2-1 written out here.
  auto code = [](double x) {
    const double y = x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1 / 2.4) - 0.055;
    return static_cast<int>(std::lround(y * 255));
  };
  for (double x : {0.001, 0.01, 0.05, 0.18, 0.3, 0.6, 0.9})
    EXPECT_EQ(srgb8_exact(static_cast<float>(x)), code(x)) << x;
  EXPECT_EQ(srgb8_exact(0.0f), 0);
  EXPECT_EQ(srgb8_exact(1.0f), 255);
  EXPECT_EQ(srgb8_exact(-3.0f), 0);
  EXPECT_EQ(srgb8_exact(7.0f), 255);
  EXPECT_EQ(srgb8_exact(std::numeric_limits<float>::quiet_NaN()), 0);
}

TEST(Srgb8, TableMatchesTheDefinitionOnSpecialValues) {
  for (float v : {0.0f, -0.0f, std::numeric_limits<float>::denorm_min(),
                  std::numeric_limits<float>::min(), -1.0f, 1.0f, std::nextafter(1.0f, 0.0f),
                  std::nextafter(1.0f, 2.0f), 2.0f, std::numeric_limits<float>::infinity(),
                  -std::numeric_limits<float>::infinity(),
                  std::numeric_limits<float>::quiet_NaN(), -std::numeric_limits<float>::quiet_NaN()})
    EXPECT_EQ(srgb8(v), srgb8_exact(v)) << v;
}

TEST(Srgb8, TableMatchesTheDefinitionAroundEveryBoundaryAndOnASample) {
  const uint32_t one = std::bit_cast<uint32_t>(1.0f);
  int mismatches = 0, boundaries = 0, decreases = 0;
  // Every 509th float of [0, 1] (about 2 million), walking the bit patterns.
  for (uint32_t bits = 0; bits <= one; bits += 509) {
    const float v = std::bit_cast<float>(bits);
    if (srgb8(v) != srgb8_exact(v)) ++mismatches;
  }
  // Each boundary between codes, found by the definition, with 4096 floats either side: the
  // table must switch at the same float, and the definition must not step back (the table's
  // bisection assumes it never does).
  for (int k = 1; k < 256; ++k) {
    uint32_t lo = 0, hi = one;
    while (hi - lo > 1) {
      const uint32_t mid = lo + (hi - lo) / 2;
      (srgb8_exact(std::bit_cast<float>(mid)) >= k ? hi : lo) = mid;
    }
    ++boundaries;
    const uint32_t from = hi > 4096 ? hi - 4096 : 0, to = std::min(one, hi + 4096);
    uint8_t previous = srgb8_exact(std::bit_cast<float>(from));
    for (uint32_t bits = from; bits <= to; ++bits) {
      const float v = std::bit_cast<float>(bits);
      const uint8_t exact = srgb8_exact(v);
      if (srgb8(v) != exact) ++mismatches;
      if (exact < previous) ++decreases;
      previous = exact;
    }
  }
  EXPECT_EQ(boundaries, 255);
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(decreases, 0);
}

// srgb8 steps at most once past the code at a bucket's start: no bucket may hold two code
// boundaries past its first float (a table that did would give codes one too low there).
TEST(Srgb8, NoBucketHoldsTwoBoundariesPastItsStart) {
  const Srgb8Table& table = srgb8_table();
  int crowded = 0, holding = 0;
  for (uint32_t b = 0; b < table.bucket.size(); ++b) {
    const uint32_t start = b << Srgb8Table::shift, end = (b + 1) << Srgb8Table::shift;
    int inside = 0;
    for (int k = 1; k < 256; ++k) {
      const uint32_t bits = std::bit_cast<uint32_t>(table.first[k]);
      if (bits > start && bits < end) ++inside;
    }
    if (inside > 1) ++crowded;
    if (inside == 1) ++holding;
  }
  EXPECT_EQ(crowded, 0);
  // Every boundary lies inside some bucket or at a bucket's start: 255 minus those at starts.
  EXPECT_GT(holding, 200);
  EXPECT_LE(holding, 255);
}

// Every float of [0, 1] (about 10^9; 10-40 s): the claim of srgb8.h in full. Disabled in the
// suite for its time; run it with
//   build/release/tests/zs_image_tests --gtest_also_run_disabled_tests --gtest_filter='*EveryFloat*'
TEST(Srgb8, DISABLED_EveryFloatOfTheUnitInterval) {
  const uint32_t one = std::bit_cast<uint32_t>(1.0f);
  uint64_t mismatches = 0, decreases = 0;
  uint8_t previous = 0;
  for (uint32_t bits = 0; bits <= one; ++bits) {
    const float v = std::bit_cast<float>(bits);
    const uint8_t exact = srgb8_exact(v);
    if (exact < previous) ++decreases;
    previous = exact;
    if (srgb8(v) != exact) ++mismatches;
  }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_EQ(decreases, 0u);
}

}  // namespace
}  // namespace zs
