// image/oiio/oiio_io: films to files and files to pixels through OpenImageIO 2.4; see
// image_io.h. Writes go to a temporary file beside the target and are renamed over it
// (DESIGN.md §4).
#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <system_error>

#include "core/error.h"
#include "image/oiio/oiio.h"

namespace zs::oiio {
namespace fs = std::filesystem;

namespace {

std::string lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

[[noreturn]] void fail_write(const std::string& path, const std::string& why, ErrorKind kind) {
  throw Error(SourceLoc{path}, "cannot write '" + path + "': " + why, kind);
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

// Linear [0, 1] (after clamping; NaN counts as 0) to an 8-bit code, rounding to nearest.
uint8_t quantize(float value) {
  if (!(value > 0.0f)) return 0;  // also catches NaN
  if (value >= 1.0f) return 255;
  return static_cast<uint8_t>(std::lround(value * 255.0f));
}

float clamp01(float value) { return value > 0.0f ? std::min(value, 1.0f) : 0.0f; }  // NaN → 0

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
  out.bytes.reserve(film.pixel_count() * channels);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const auto& c = film.rgba(x, y);
      // OETF after clamping: sRGB is defined on [0, 1], and 8 bits can hold nothing outside it.
      for (int k = 0; k < 3; ++k) out.bytes.push_back(quantize(srgb_encode(clamp01(c[k]))));
    }
  }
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

// Pushes the temporary's bytes to the disk before the rename, so that after a crash the target
// is either the old file or the complete new one, never a renamed empty file.
void sync_file(const std::string& file, const std::string& target) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const std::string why = std::strerror(errno);
    if (fd >= 0) ::close(fd);
    fail_write(target, why, ErrorKind::runtime);
  }
  ::close(fd);
}

std::string temp_path_for(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  // Same directory (so the rename stays on one file system), hidden, and ending in the target's
  // extension so OpenImageIO still picks the format from the name.
  // Built by appending: `"." + std::string` trips a false -Wrestrict in GCC 12 (PR 105329).
  std::string name(".");
  name += target.stem().string();
  name += ".tmp.";
  name += std::to_string(::getpid());
  name += ".";
  name += std::to_string(counter.fetch_add(1));
  name += target.extension().string();
  return (target.parent_path() / name).string();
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

  const std::string temp = temp_path_for(fs::path(path));
  try {
    write_with_oiio(temp, path, encoded);
    sync_file(temp, path);
    std::error_code ec;
    fs::rename(temp, path, ec);
    if (ec) fail_write(path, ec.message(), ErrorKind::runtime);
  } catch (...) {
    std::error_code ignored;
    fs::remove(temp, ignored);  // the old target, if any, was never touched
    throw;
  }
}

}  // namespace zs::oiio
