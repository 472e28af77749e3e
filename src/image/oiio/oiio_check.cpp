// image/oiio/oiio_check: whole-file decoding of input images before the TextureSystem sees
// them; see image_check.h.

#include <algorithm>
#include <memory>
#include <vector>

#include <fmt/format.h>
#include <OpenImageIO/imageio.h>

#include "image/oiio/oiio.h"

namespace zs::oiio {

namespace {

/// OIIO's messages end with newlines and may repeat; keep the first line.
std::string first_line(std::string message) {
  const size_t end = message.find('\n');
  if (end != std::string::npos) message.resize(end);
  return message.empty() ? "unknown OpenImageIO error" : message;
}

[[noreturn]] void fail_image(const std::string& path, const SourceLoc& where,
                             const std::string& what) {
  throw Error(where, fmt::format("cannot read image '{}': {}", path, what));
}

/// Opens `path` and checks the size its header declares.
std::unique_ptr<OIIO::ImageInput> open_checked(const std::string& path, const SourceLoc& where) {
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path);
  if (!in) fail_image(path, where, first_line(OIIO::geterror()));
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width < 1 || spec.height < 1 || spec.depth != 1 || spec.nchannels < 1)
    fail_image(path, where, fmt::format("unusable size {}×{}×{} with {} channels", spec.width,
                                        spec.height, spec.depth, spec.nchannels));
  const std::int64_t pixels = std::int64_t{spec.width} * spec.height;
  if (spec.width > kMaxTextureSide || spec.height > kMaxTextureSide || pixels > kMaxTexturePixels)
    fail_image(path, where, fmt::format("{}×{} pixels is above the limit of {} a side and {} in all",
                                        spec.width, spec.height, kMaxTextureSide,
                                        kMaxTexturePixels));
  return in;
}

}  // namespace

ImageExtent image_extent(const std::string& path, const SourceLoc& where) {
  const OIIO::ImageSpec spec = open_checked(path, where)->spec();
  return ImageExtent{spec.width, spec.height, spec.nchannels};
}

ImageExtent check_image_file(const std::string& path, const SourceLoc& where) {
  std::unique_ptr<OIIO::ImageInput> in = open_checked(path, where);
  const OIIO::ImageSpec spec = in->spec();
  const size_t row = static_cast<size_t>(spec.width) * static_cast<size_t>(spec.nchannels);
  bool ok = true;
  if (spec.tile_width == 0) {
    // Scanline files: a band of rows at a time, so memory stays small whatever the size.
    const int band = std::max(1, static_cast<int>((size_t{1} << 22) / row));
    std::vector<unsigned char> buffer(row * static_cast<size_t>(std::min(band, spec.height)));
    for (int y = spec.y; ok && y < spec.y + spec.height; y += band) {
      const int end = std::min(y + band, spec.y + spec.height);
      ok = in->read_scanlines(0, 0, y, end, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8,
                              buffer.data());
    }
  } else {
    std::vector<unsigned char> buffer(row * static_cast<size_t>(spec.height));
    ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, buffer.data());
  }
  if (!ok || in->has_error()) fail_image(path, where, first_line(in->geterror()));
  in->close();
  return ImageExtent{spec.width, spec.height, spec.nchannels};
}

}  // namespace zs::oiio
