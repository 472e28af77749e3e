// image/oiio/oiio_io: films to files and files to pixels through OpenImageIO 2.4; see
// image_io.h. Writes go to a temporary file beside the target and are renamed over it
// (docs/architecture.md §4).
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <system_error>

#include "core/error.h"
#include "core/text.h"
#include "image/image_file.h"
#include "image/oiio/oiio.h"

namespace zs::oiio {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail_write(const std::string& path, const std::string& why, ErrorKind kind) {
  fail_image_write(path, why, kind);
}

[[noreturn]] void fail_read(const std::string& path, const std::string& why, ErrorKind kind) {
  throw Error(SourceLoc{path}, "cannot read '" + path + "': " + why, kind);
}

// OIIO's error text, or a placeholder when it gave none (an empty "cannot write 'x': " helps no
// one).
std::string oiio_message(std::string message) {
  while (!message.empty() && std::isspace(static_cast<unsigned char>(message.back()))) {
    message.pop_back();
  }
  return message.empty() ? std::string("OpenImageIO reported no reason") : message;
}

// The pixels of `film` laid out for `format`, with the matching ImageSpec.
struct Encoded {
  OIIO::ImageSpec spec;
  std::vector<uint8_t> bytes;  // PNG, JPEG
  std::vector<float> floats;   // EXR
  const void* data() const {
    return bytes.empty() ? static_cast<const void*>(floats.data()) : bytes.data();
  }
  OIIO::TypeDesc type() const {
    return bytes.empty() ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8;
  }
};

Encoded encode(const Film& film, ImageFormat format) {
  const int w = film.width();
  const int h = film.height();
  Encoded out;
  if (format == ImageFormat::exr) {
    // Linear float channels: a film of 8-bit codes (FilmPlanes::srgb8) has none to give.
    if (film.planes().srgb8)
      throw Error(SourceLoc{}, "an EXR needs a film of linear colour, not of sRGB codes",
                  ErrorKind::runtime);
    out.spec = OIIO::ImageSpec(w, h, 8, OIIO::TypeDesc::FLOAT);
    out.spec.channelnames = {"R", "G", "B", "A", "Z", "N.x", "N.y", "N.z"};
    out.spec.alpha_channel = 3;
    out.spec.z_channel = 4;
    out.spec.attribute("compression", "zip");
    out.spec.attribute("oiio:ColorSpace", "Linear");
    out.floats.reserve(film.pixel_count() * 8);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const auto& c = film.rgba(x, y);
        const auto& n = film.normal(x, y);
        out.floats.insert(out.floats.end(),
                          {c[0], c[1], c[2], c[3], film.depth(x, y), n[0], n[1], n[2]});
      }
    }
    return out;
  }

  // PNG and JPEG are opaque RGB: the film's colour already has the background composited in,
  // so an alpha channel would make viewers composite it a second time. EXR keeps A (coverage).
  constexpr int channels = 3;
  out.spec = OIIO::ImageSpec(w, h, channels, OIIO::TypeDesc::UINT8);
  out.spec.attribute("oiio:ColorSpace", "sRGB");
  if (format == ImageFormat::jpeg) out.spec.attribute("Compression", "jpeg:95");
  out.bytes = srgb8_rgb(film);
  return out;
}

// Writes `encoded` to `file` (the temporary), reporting failures against `target`.
void write_with_oiio(const std::string& file, const std::string& target, const Encoded& encoded) {
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(file);
  if (!out) fail_write(target, oiio_message(OIIO::geterror()), ErrorKind::runtime);
  if (!out->open(file, encoded.spec)) {
    fail_write(target, oiio_message(out->geterror()), ErrorKind::runtime);
  }
  if (!out->write_image(encoded.type(), encoded.data())) {
    const std::string message = oiio_message(out->geterror());
    out->close();
    fail_write(target, message, ErrorKind::runtime);
  }
  if (!out->close()) fail_write(target, oiio_message(out->geterror()), ErrorKind::runtime);
}

}  // namespace

LoadedImage read_image(const std::string& path, bool decode_srgb) {
  std::error_code ec;
  if (!fs::exists(path, ec)) fail_read(path, "file does not exist", ErrorKind::input);
  if (fs::is_directory(path, ec)) fail_read(path, "it is a directory", ErrorKind::input);

  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // the values as stored, not premultiplied
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path, &config);
  if (!in) fail_read(path, oiio_message(OIIO::geterror()), ErrorKind::runtime);

  const OIIO::ImageSpec& spec = in->spec();
  LoadedImage image;
  image.width = spec.width;
  image.height = spec.height;
  image.channels = spec.nchannels;
  image.channel_names = spec.channelnames;
  image.pixels.resize(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data())) {
    fail_read(path, oiio_message(in->geterror()), ErrorKind::runtime);
  }

  const bool srgb = lowercase(spec.get_string_attribute("oiio:ColorSpace")) == "srgb";
  if (decode_srgb && srgb && !spec.format.is_floating_point()) {
    for (size_t i = 0; i < image.pixels.size(); ++i) {
      const int c = static_cast<int>(i % spec.nchannels);
      if (c != spec.alpha_channel) image.pixels[i] = srgb_decode(image.pixels[i]);
    }
  }
  in->close();
  return image;
}

void write_image(const std::string& path, const Film& film) {
  check_writable(path);
  const ImageFormat format = image_format_for(path);
  if (film.width() <= 0 || film.height() <= 0) {
    fail_write(path, "the image is empty", ErrorKind::runtime);
  }
  const Encoded encoded = encode(film, format);

  write_through_temp(path, [&](const std::string& temp) { write_with_oiio(temp, path, encoded); });
}

}  // namespace zs::oiio
