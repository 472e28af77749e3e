// image/image_check: reads an input image (a texture or an environment map) once, whole, before
// it is handed to OpenImageIO's TextureSystem, which reads lazily and turns a truncated or
// corrupt file into black texels with a libpng message instead of an error.
#pragma once

#include <cstdint>
#include <string>

#include "core/error.h"

namespace zs {

/// The largest texture or environment image accepted: 32768 pixels a side and 2^28 pixels in
/// all (1 GiB as 8-bit RGBA); a header that declares more is refused before any pixel is read.
inline constexpr int kMaxTextureSide = 32768;
inline constexpr std::int64_t kMaxTexturePixels = std::int64_t{1} << 28;

struct ImageExtent {
  int width = 0;
  int height = 0;
  int channels = 0;
};

/// Opens `path`, checks its size against the limits and decodes every pixel of its first
/// image, a few scanlines at a time. Throws an input error at `where` naming the file on any
/// failure (not an image, truncated, corrupt, too large).
ImageExtent check_image_file(const std::string& path, const SourceLoc& where);

/// The size the header of `path` declares (nothing decoded); errors as check_image_file.
ImageExtent image_extent(const std::string& path, const SourceLoc& where);

}  // namespace zs
