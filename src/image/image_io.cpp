// image/image_io: the format rules and sRGB curves; PNG is written through libpng here, the
// rest goes to the image backend (image_backend.h, src/image/oiio/oiio_io.cpp). See image_io.h.
#include "image/image_io.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <system_error>

#include "core/error.h"
#include "core/text.h"
#include "image/image_backend.h"
#include "image/image_file.h"
#include "image/png_writer.h"

namespace zs {
namespace fs = std::filesystem;

namespace {

std::string quoted(const std::string& text) { return "'" + text + "'"; }

[[noreturn]] void fail_write(const std::string& path, const std::string& why, ErrorKind kind) {
  throw Error(SourceLoc{path}, "cannot write " + quoted(path) + ": " + why, kind);
}

}  // namespace

int LoadedImage::channel_index(const std::string& name) const {
  const auto it = std::find(channel_names.begin(), channel_names.end(), name);
  return it == channel_names.end() ? -1 : static_cast<int>(it - channel_names.begin());
}

ImageFormat image_format_for(const std::string& path) {
  const std::string ext = lowercase(fs::path(path).extension().string());
  if (ext == ".png") return ImageFormat::png;
  if (ext == ".jpg" || ext == ".jpeg") return ImageFormat::jpeg;
  if (ext == ".exr") return ImageFormat::exr;
  const std::string shown = ext.empty() ? "no extension" : "unknown extension " + quoted(ext);
  fail_write(path, shown + " (expected .png, .jpg, .jpeg or .exr)", ErrorKind::input);
}

void check_writable(const std::string& path) {
  image_format_for(path);
  const fs::path target(path);
  const fs::path parent = target.parent_path();
  const std::string dir = parent.empty() ? std::string(".") : parent.string();
  std::error_code ec;
  const fs::file_status status = fs::status(dir, ec);
  if (!fs::exists(status)) {
    fail_write(path, "directory " + quoted(dir) + " does not exist", ErrorKind::input);
  }
  if (!fs::is_directory(status)) {
    fail_write(path, quoted(dir) + " is not a directory", ErrorKind::input);
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    fail_write(path, "directory " + quoted(dir) + " is not writable", ErrorKind::input);
  }
  if (fs::is_directory(target, ec)) fail_write(path, "it is a directory", ErrorKind::input);
}

void write_image(const std::string& path, const Film& film) {
  // PNG, the usual output, through libpng here; JPEG and EXR through the image backend.
  if (image_format_for(path) != ImageFormat::png) return image_backend().write_image(path, film);
  check_writable(path);
  if (film.width() <= 0 || film.height() <= 0) {
    fail_write(path, "the image is empty", ErrorKind::runtime);
  }
  // A film of sRGB codes is written in place; a linear one is encoded first.
  std::vector<uint8_t> encoded;
  if (!film.planes().srgb8) encoded = srgb8_rgb(film);
  const uint8_t* rgb = film.planes().srgb8 ? film.srgb8_bytes() : encoded.data();
  write_through_temp(path, [&](const std::string& temp) {
    write_png(temp, path, rgb, film.width(), film.height());
  });
}

LoadedImage read_image(const std::string& path) { return image_backend().read_image(path, true); }

LoadedImage read_image_values(const std::string& path) {
  return image_backend().read_image(path, false);
}

float srgb_encode(float linear) {
  // IEC 61966-2-1; computed in double so that decode(encode(x)) round-trips to float precision.
  const double x = linear;
  const double y = x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
  return static_cast<float>(y);
}

float srgb_decode(float encoded) {
  const double y = encoded;
  const double x = y <= 0.04045 ? y / 12.92 : std::pow((y + 0.055) / 1.055, 2.4);
  return static_cast<float>(x);
}

}  // namespace zs
