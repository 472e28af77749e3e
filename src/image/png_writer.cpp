#include "image/png_writer.h"

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>

#include "image/image_file.h"

namespace zs {
namespace {

/// libpng reports errors by longjmp; the message waits here until the jump has landed.
struct PngError {
  char message[256] = "libpng reported no reason";
};

void on_error(png_structp png, png_const_charp message) {
  auto* error = static_cast<PngError*>(png_get_error_ptr(png));
  std::snprintf(error->message, sizeof error->message, "%s", message);
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

/// The libpng calls, with nothing but trivially destructible locals between setjmp and any
/// longjmp; returns false with `error` set on failure.
bool encode(std::FILE* out, const png_bytep* rows, int w, int h, PngError& error) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, on_error, on_warning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, out);
  png_set_IHDR(png, info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_ABSOLUTE);
  png_set_oFFs(png, info, 0, 0, PNG_OFFSET_PIXEL);
  char key[] = "oiio:ColorSpace";
  char value[] = "sRGB";
  png_text text{};
  text.compression = PNG_TEXT_COMPRESSION_NONE;
  text.key = key;
  text.text = value;
  png_set_text(png, info, &text, 1);
  // No per-row filter (libpng's adaptive choice tries all five on every row) and zlib level 6,
  // pinned: renders (flat background, smooth shading) then write 3-4x faster at about the same
  // size (bench/HISTORY.md, session 3: PNG size against time); the pixels are the same.
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  png_set_compression_level(png, 6);
  png_set_rows(png, info, const_cast<png_bytepp>(rows));
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

void write_png(const std::string& file, const std::string& target, const std::vector<uint8_t>& rgb,
               int w, int h) {
  std::vector<png_bytep> rows(static_cast<size_t>(h));
  for (int y = 0; y < h; ++y)
    rows[static_cast<size_t>(y)] = const_cast<png_bytep>(rgb.data() + static_cast<size_t>(y) * w * 3);
  std::FILE* out = std::fopen(file.c_str(), "wb");
  if (!out) fail_image_write(target, std::strerror(errno), ErrorKind::runtime);
  PngError error;
  const bool encoded = encode(out, rows.data(), w, h, error);
  const bool closed = std::fclose(out) == 0;
  if (!encoded) fail_image_write(target, error.message, ErrorKind::runtime);
  if (!closed) fail_image_write(target, std::strerror(errno), ErrorKind::runtime);
}

}  // namespace zs
