// image/srgb8: the threshold table behind srgb8; see srgb8.h.
#include "image/srgb8.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>

#include "image/image_io.h"

namespace zs {

Srgb8Table::Srgb8Table() {
  // Positive floats order like their bit patterns, so bisect on the patterns of [0, 1].
  static_assert(std::bit_cast<uint32_t>(1.0f) == one);
  for (int k = 1; k < 256; ++k) {
    uint32_t lo = 0, hi = one;  // code(lo) < k ≤ code(hi)
    while (hi - lo > 1) {
      const uint32_t mid = lo + (hi - lo) / 2;
      (srgb8_exact(std::bit_cast<float>(mid)) >= k ? hi : lo) = mid;
    }
    first[k] = std::bit_cast<float>(hi);
  }
  first[256] = std::numeric_limits<float>::infinity();
  for (uint32_t b = 0; b < bucket.size(); ++b) {
    const float v = std::bit_cast<float>(b << shift);
    bucket[b] = static_cast<uint8_t>(std::upper_bound(first.begin() + 1, first.end(), v) -
                                     (first.begin() + 1));
  }
}

uint8_t srgb8_exact(float linear) {
  // NaN and anything ≤ 0 clamp to 0; the OETF is defined on [0, 1] only.
  const float clamped = linear > 0.0f ? std::min(linear, 1.0f) : 0.0f;
  const float encoded = srgb_encode(clamped);
  if (!(encoded > 0.0f)) return 0;
  if (encoded >= 1.0f) return 255;
  return static_cast<uint8_t>(std::lround(encoded * 255.0f));
}

}  // namespace zs
