#include "image/png_writer.h"

#include <png.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>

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

/// The zlib stream of a PNG's image data — each row as filter type 0 (none) and its bytes —
/// deflated in bands of rows on all cores (pigz's scheme): each band a raw deflate stream primed
/// with the 32 KiB of image data before it and ended on a byte boundary by a sync flush, the last
/// one finished; between the zlib header and the Adler-32 of the whole, their concatenation is
/// one valid stream. No filter and zlib level 6, pinned: renders (flat background, smooth
/// shading) write 3-4x faster than with libpng's adaptive filters at about the same size
/// (bench/HISTORY.md, session 3: PNG size against time). The rows are read in place, and nothing
/// the size of the image is allocated or zeroed: in a one-shot process every fresh page is a
/// fault. Empty on a zlib failure (out of memory).
std::vector<uint8_t> image_data(const uint8_t* rgb, int w, int h) {
  const size_t row = static_cast<size_t>(w) * 3, line = row + 1;
  // A band per core, and of at least 64 rows and 128 KiB, so that priming and flushes cost
  // next to nothing; twice as many as cores for balance when there are enough rows.
  const size_t min_rows = std::max<size_t>(64, (size_t{128} << 10) / line + 1);
  const size_t most = 2 * static_cast<size_t>(tbb::this_task_arena::max_concurrency());
  const int bands = static_cast<int>(std::clamp<size_t>(static_cast<size_t>(h) / min_rows, 1, most));
  struct Band {
    std::unique_ptr<uint8_t[]> out;  // not value-initialised: only what deflate writes is touched
    size_t size = 0;
    uLong adler = 0;
    bool failed = false;
  };
  std::vector<Band> band(static_cast<size_t>(bands));
  auto first_row = [&](int b) { return static_cast<int>(static_cast<int64_t>(h) * b / bands); };
  static const uint8_t filter_none = 0;
  tbb::parallel_for(0, bands, [&](int b) {
    Band& o = band[static_cast<size_t>(b)];
    const int y0 = first_row(b), y1 = first_row(b + 1);
    z_stream z{};
    if (deflateInit2(&z, 6, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
      o.failed = true;
      return;
    }
    if (b > 0) {
      // The last 32 KiB of the data before the band: the window the decoder will hold.
      std::vector<uint8_t> window;
      for (int y = y0 - 1; y >= 0 && window.size() < 32768; --y) {
        window.insert(window.begin(), rgb + static_cast<size_t>(y) * row, rgb + (y + 1) * row);
        window.insert(window.begin(), filter_none);
      }
      const size_t keep = std::min<size_t>(window.size(), 32768);
      deflateSetDictionary(&z, window.data() + window.size() - keep, static_cast<uInt>(keep));
    }
    const size_t bytes = static_cast<size_t>(y1 - y0) * line;
    const size_t capacity = deflateBound(&z, static_cast<uLong>(bytes)) + 16;
    o.out.reset(new uint8_t[capacity]);
    z.next_out = o.out.get();
    z.avail_out = static_cast<uInt>(capacity);
    o.adler = adler32(0, nullptr, 0);
    for (int y = y0; y < y1 && !o.failed; ++y) {
      const uint8_t* pixels = rgb + static_cast<size_t>(y) * row;
      o.adler = adler32(adler32(o.adler, &filter_none, 1), pixels, static_cast<uInt>(row));
      z.next_in = const_cast<uint8_t*>(&filter_none);
      z.avail_in = 1;
      o.failed = deflate(&z, Z_NO_FLUSH) != Z_OK;
      z.next_in = const_cast<uint8_t*>(pixels);
      z.avail_in = static_cast<uInt>(row);
      const bool last = y + 1 == y1;
      const int flush = !last ? Z_NO_FLUSH : b + 1 == bands ? Z_FINISH : Z_SYNC_FLUSH;
      const int status = deflate(&z, flush);
      o.failed = o.failed || z.avail_in != 0 ||
                 !(flush == Z_FINISH ? status == Z_STREAM_END : status == Z_OK);
    }
    o.size = capacity - z.avail_out;
    deflateEnd(&z);
  });
  size_t total = 6;
  for (const Band& o : band) {
    if (o.failed) return {};
    total += o.size;
  }
  std::vector<uint8_t> stream;
  stream.reserve(total);
  stream = {0x78, 0x9c};  // deflate, 32 KiB window, default level
  uLong check = band[0].adler;
  for (int b = 0; b < bands; ++b) {
    const Band& o = band[static_cast<size_t>(b)];
    stream.insert(stream.end(), o.out.get(), o.out.get() + o.size);
    if (b > 0)
      check = adler32_combine(check, o.adler,
                              static_cast<z_off_t>(first_row(b + 1) - first_row(b)) *
                                  static_cast<z_off_t>(line));
  }
  for (int shift = 24; shift >= 0; shift -= 8) stream.push_back(static_cast<uint8_t>(check >> shift));
  return stream;
}

/// The libpng calls, with nothing but trivially destructible locals between setjmp and any
/// longjmp; returns false with `error` set on failure. libpng writes the signature and the
/// header chunks; the image data, deflated beforehand (image_data), goes in as IDAT chunks and
/// IEND closes the file.
bool encode(std::FILE* out, const std::vector<uint8_t>& idat, int w, int h, PngError& error) {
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
  png_write_info(png, info);
  // IDAT chunks of at most 1 MiB (any split of the stream is valid; readers stream them).
  constexpr size_t chunk = size_t{1} << 20;
  static const png_byte idat_name[5] = {'I', 'D', 'A', 'T', 0};
  static const png_byte iend_name[5] = {'I', 'E', 'N', 'D', 0};
  for (size_t at = 0; at < idat.size(); at += chunk)
    png_write_chunk(png, idat_name, idat.data() + at, std::min(chunk, idat.size() - at));
  png_write_chunk(png, iend_name, nullptr, 0);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

void write_png(const std::string& file, const std::string& target, const uint8_t* rgb, int w,
               int h) {
  const std::vector<uint8_t> idat = image_data(rgb, w, h);
  if (idat.empty()) fail_image_write(target, "zlib could not compress the image", ErrorKind::runtime);
  std::FILE* out = std::fopen(file.c_str(), "wb");
  if (!out) fail_image_write(target, std::strerror(errno), ErrorKind::runtime);
  PngError error;
  const bool encoded = encode(out, idat, w, h, error);
  const bool closed = std::fclose(out) == 0;
  if (!encoded) fail_image_write(target, error.message, ErrorKind::runtime);
  if (!closed) fail_image_write(target, std::strerror(errno), ErrorKind::runtime);
}

}  // namespace zs
