// image/srgb8: the threshold table behind srgb8; see srgb8.h.
#include "image/srgb8.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <vector>

#include "image/image_io.h"

namespace zs {
namespace {

/// first[k] (k = 1…255): the smallest float in (0, 1] whose code is k or more, i.e.
/// srgb8_exact(v) = #{k : v ≥ first[k]}; first[0] = 0 and first[256] = +inf bound the walk.
/// bucket[b]: the code of the float with bit pattern b·2^16, the first of its bucket.
struct Thresholds {
  static constexpr int shift = 16;
  std::array<float, 257> first{};
  std::vector<uint8_t> bucket;
  Thresholds() {
    // Positive floats order like their bit patterns, so bisect on the patterns of [0, 1].
    const uint32_t one = std::bit_cast<uint32_t>(1.0f);
    for (int k = 1; k < 256; ++k) {
      uint32_t lo = 0, hi = one;  // code(lo) < k ≤ code(hi)
      while (hi - lo > 1) {
        const uint32_t mid = lo + (hi - lo) / 2;
        (srgb8_exact(std::bit_cast<float>(mid)) >= k ? hi : lo) = mid;
      }
      first[k] = std::bit_cast<float>(hi);
    }
    first[256] = std::numeric_limits<float>::infinity();
    // A bucket spans 2^16 floats, under 1/128 of its values: at most about one code boundary.
    bucket.resize((one >> shift) + 1);
    for (uint32_t b = 0; b < bucket.size(); ++b) {
      const float v = std::bit_cast<float>(b << shift);
      bucket[b] = static_cast<uint8_t>(std::upper_bound(first.begin() + 1, first.end(), v) -
                                       (first.begin() + 1));
    }
  }
};

}  // namespace

uint8_t srgb8_exact(float linear) {
  // NaN and anything ≤ 0 clamp to 0; the OETF is defined on [0, 1] only.
  const float clamped = linear > 0.0f ? std::min(linear, 1.0f) : 0.0f;
  const float encoded = srgb_encode(clamped);
  if (!(encoded > 0.0f)) return 0;
  if (encoded >= 1.0f) return 255;
  return static_cast<uint8_t>(std::lround(encoded * 255.0f));
}

uint8_t srgb8(float linear) {
  static const Thresholds table;  // built once, thread-safe (C++11 statics)
  if (!(linear > 0.0f)) return 0;  // also NaN, as srgb8_exact
  if (linear >= 1.0f) return 255;
  // The code at the start of the bucket, then up past the boundaries inside it (zero or one).
  unsigned code = table.bucket[std::bit_cast<uint32_t>(linear) >> Thresholds::shift];
  while (linear >= table.first[code + 1]) ++code;
  return static_cast<uint8_t>(code);
}

}  // namespace zs
