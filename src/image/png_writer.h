// image/png_writer: PNG output through libpng, in the executable itself: the common output of
// `render` needs no OpenImageIO (whose ~260 libraries take ~0.4 s to load, image_backend.h).
// The file carries what OpenImageIO's PNG writer put there (sRGB, gAMA, cHRM, oFFs, the
// oiio:ColorSpace text), so OpenImageIO reads it back the same.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace zs {

/// Writes `rgb` (w·h·3 bytes, sRGB-encoded, row-major from the top-left) to `file` as an 8-bit
/// RGB PNG. Throws a runtime zs::Error against `target` (the name the user gave) on failure.
void write_png(const std::string& file, const std::string& target, const uint8_t* rgb, int w,
               int h);

}  // namespace zs
