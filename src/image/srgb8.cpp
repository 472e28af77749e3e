// image/srgb8: the threshold table behind srgb8; see srgb8.h.
#include "image/srgb8.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>

#include "image/image_io.h"

namespace zs {
namespace {

/// first[k] (k = 1…255): the smallest float in (0, 1] whose code is k or more, i.e.
/// srgb8_exact(v) = #{k : v ≥ first[k]}; first[0] = 0 pads the table to 256 for the search.
struct Thresholds {
  std::array<float, 256> first{};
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
  // Branch-free binary search: the count of thresholds ≤ linear among first[1…255].
  const float* t = table.first.data();
  unsigned code = 0;
  for (unsigned step = 128; step > 0; step >>= 1)
    if (t[code + step] <= linear) code += step;
  return static_cast<uint8_t>(code);
}

}  // namespace zs
