// image/srgb8: linear float to the 8-bit sRGB code a PNG/JPEG stores, by a table of the 255
// code thresholds instead of a pow per channel, giving the same code for every float.
#pragma once

#include <array>
#include <bit>
#include <cstdint>

namespace zs {

/// The 8-bit code of a linear value by definition: clamp to [0, 1] (NaN → 0), sRGB-encode
/// (srgb_encode), round to the nearest of 0…255. One pow per call.
uint8_t srgb8_exact(float linear);

/// The table behind srgb8. first[k] (k = 1…255): the smallest float in (0, 1] whose code is k
/// or more, i.e. srgb8_exact(v) = #{k : v ≥ first[k]}; first[0] = 0 and first[256] = +inf bound
/// the walk. bucket[b]: the code of the float with bit pattern b·2^16, the first of its bucket.
struct Srgb8Table {
  static constexpr int shift = 16;
  static constexpr uint32_t one = 0x3f800000u;  ///< the bit pattern of 1.0f
  std::array<float, 257> first{};
  std::array<uint8_t, (one >> shift) + 1> bucket{};
  /// Found by bisection over the float bit patterns of [0, 1] with srgb8_exact itself, which
  /// is non-decreasing (tests/image/srgb8_test.cpp).
  Srgb8Table();
};

/// The table, built on first use (thread-safe: C++11 statics); inline, so that a caller's
/// srgb8 costs a predicted branch on the guard instead of a call.
inline const Srgb8Table& srgb8_table() {
  static const Srgb8Table table;
  return table;
}

/// The same code as srgb8_exact for every float, from the code at the start of its bucket and
/// one step up past the boundary inside it, if any: a bucket spans 2^16 floats, at most 1/128
/// of its values, and successive codes' first floats are at least 1/112 of their value apart
/// (at 1, where the curve is flattest relative to its value), so a bucket holds at most one
/// boundary past its first float (tests/image/srgb8_test.cpp checks every bucket). The step is a comparison added, not a branch: in a
/// picture's smooth gradients a branch on it is taken at random. `table` is srgb8_table(),
/// fetched once by a caller that encodes many pixels.
inline uint8_t srgb8(float linear, const Srgb8Table& table) {
  if (!(linear > 0.0f)) return 0;  // also NaN, as srgb8_exact
  if (linear >= 1.0f) return 255;
  const unsigned code = table.bucket[std::bit_cast<uint32_t>(linear) >> Srgb8Table::shift];
  return static_cast<uint8_t>(code + (linear >= table.first[code + 1] ? 1u : 0u));
}
inline uint8_t srgb8(float linear) { return srgb8(linear, srgb8_table()); }

}  // namespace zs
