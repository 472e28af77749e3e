// image/srgb8: linear float to the 8-bit sRGB code a PNG/JPEG stores, by a table of the 255
// code thresholds instead of a pow per channel, giving the same code for every float.
#pragma once

#include <cstdint>

namespace zs {

/// The 8-bit code of a linear value by definition: clamp to [0, 1] (NaN → 0), sRGB-encode
/// (srgb_encode), round to the nearest of 0…255. One pow per call.
uint8_t srgb8_exact(float linear);

/// The same code as srgb8_exact for every float, from the smallest linear value of each code
/// (found once, by bisection over the float bit patterns of [0, 1] with srgb8_exact itself,
/// which is non-decreasing: tests/image/srgb8_test.cpp) and a table of the code at every 2^16th
/// float, from which at most a step or two lead to the answer.
uint8_t srgb8(float linear);

}  // namespace zs
