// image/oiio/oiio_draw: text, resizing, contact sheets and cube-cross cutting through
// ImageBufAlgo, for heat-map labels, the gallery and cube-map environments.
#include <algorithm>
#include <cstdio>
#include <string>

#include <fmt/format.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "image/oiio/oiio.h"

namespace zs::oiio {
namespace {

OIIO::ImageBuf to_buf(const Film& film) {
  OIIO::ImageBuf buf(OIIO::ImageSpec(film.width(), film.height(), 3, OIIO::TypeDesc::FLOAT));
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) buf.setpixel(x, y, film.rgba(x, y).data(), 3);
  return buf;
}

Film to_film(const OIIO::ImageBuf& buf) {
  const OIIO::ROI roi = buf.roi();
  Film film(roi.width(), roi.height());
  for (int y = 0; y < roi.height(); ++y)
    for (int x = 0; x < roi.width(); ++x) {
      float p[3] = {0, 0, 0};
      buf.getpixel(roi.xbegin + x, roi.ybegin + y, p, 3);
      film.rgba(x, y) = {p[0], p[1], p[2], 1};
    }
  return film;
}

OIIO::ImageBuf resized_buf(const Film& film, int n) {
  const OIIO::ImageBuf src = to_buf(film);
  if (film.width() == n && film.height() == n) return src;
  return OIIO::ImageBufAlgo::resize(src, "", 0, OIIO::ROI(0, n, 0, n, 0, 1, 0, 3));
}

/// Draws labels onto the contact sheet; after the first failure (no font) it draws nothing and
/// the sheet goes out without labels.
class Labeller {
 public:
  explicit Labeller(OIIO::ImageBuf& sheet) : sheet_(sheet) {}

  void draw(int centre_x, int baseline_y, int max_width, const std::string& label) {
    if (!working_) return;
    std::string text = ascii(label);
    constexpr int font_size = 13;
    // Shorten until it fits the cell, ending in an ellipsis.
    for (bool cut = false;; cut = true) {
      const std::string shown = cut ? text + "..." : text;
      const OIIO::ROI extent = OIIO::ImageBufAlgo::text_size(shown, font_size, font_);
      if (!extent.defined()) {
        fail_once();
        return;
      }
      if (extent.width() <= max_width || text.size() <= 1) {
        text = shown;
        break;
      }
      text.pop_back();
      while (!text.empty() && text.back() == ' ') text.pop_back();
    }
    const float colour[3] = {0.85f, 0.8f, 0.7f};
    if (!OIIO::ImageBufAlgo::render_text(sheet_, centre_x, baseline_y, text, font_size, font_,
                                         colour, OIIO::ImageBufAlgo::TextAlignX::Center))
      fail_once();
  }

 private:
  /// OpenImageIO 2.4's render_text draws only ASCII reliably (ß comes out as a box, … as &):
  /// transliterate what the catalog uses, '?' for the rest.
  static std::string ascii(const std::string& s) {
    std::string out;
    for (size_t i = 0; i < s.size(); ++i) {
      const auto c = static_cast<unsigned char>(s[i]);
      if (c < 0x80) {
        out += s[i];
      } else if (s.compare(i, 2, "ß") == 0) {
        out += "ss";
        ++i;
      } else if ((c & 0xC0) == 0xC0) {
        out += '?';  // the lead byte of any other code point; continuation bytes are dropped
      }
    }
    return out;
  }
  void fail_once() {
    working_ = false;
    std::string why = sheet_.geterror();
    if (why.empty()) why = OIIO::geterror();
    std::fprintf(stderr, "gallery: the contact sheet has no labels (font '%s': %s)\n", font_,
                 why.empty() ? "cannot be used" : why.c_str());
  }

  OIIO::ImageBuf& sheet_;
  const char* font_ = "DejaVuSans";
  bool working_ = true;
};

}  // namespace

std::vector<float> text_coverage(int w, int h, int x, int y, const std::string& text, int size,
                                 const std::string& font) {
  OIIO::ImageBuf buf(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT));
  const float white[3] = {1, 1, 1};
  if (!OIIO::ImageBufAlgo::render_text(buf, x, y, text, size, font, white)) return {};
  std::vector<float> coverage(static_cast<size_t>(w) * static_cast<size_t>(h));
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      float p[3];
      buf.getpixel(i, j, p, 3);
      coverage[static_cast<size_t>(j) * w + i] = p[0];
    }
  return coverage;
}

Film resized(const Film& film, int n) { return to_film(resized_buf(film, n)); }

Film contact_sheet(const ContactSheetLayout& layout) {
  const int n = static_cast<int>(layout.tiles.size());
  const int columns = std::max(1, layout.columns);
  const int rows = (n + columns - 1) / columns;
  const int cell_w = layout.tile + layout.gap, cell_h = layout.tile + layout.label + layout.gap;
  const int width = columns * cell_w + layout.gap, height = rows * cell_h + layout.gap;
  OIIO::ImageBuf sheet(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::FLOAT));
  const float wall[3] = {0.008f, 0.009f, 0.011f};
  OIIO::ImageBufAlgo::fill(sheet, wall);
  Labeller labeller(sheet);
  for (int i = 0; i < n; ++i) {
    const int x0 = layout.gap + (i % columns) * cell_w, y0 = layout.gap + (i / columns) * cell_h;
    if (layout.tiles[i]) {
      OIIO::ImageBufAlgo::paste(sheet, x0, y0, 0, 0, resized_buf(*layout.tiles[i], layout.tile));
    } else {
      const float failed[3] = {0.12f, 0.015f, 0.015f};
      OIIO::ImageBufAlgo::fill(sheet, failed,
                               OIIO::ROI(x0, x0 + layout.tile, y0, y0 + layout.tile, 0, 1, 0, 3));
    }
    labeller.draw(x0 + layout.tile / 2, y0 + layout.tile + layout.label - 7, layout.tile - 4,
                  layout.labels[i]);
  }
  return to_film(sheet);
}

std::string cut_cube_cross(const std::string& path, const int (&cells)[6][2],
                           const std::filesystem::path& dir, std::array<std::string, 6>& files) {
  // Read in the file's own pixel type: an 8-bit cross holds sRGB-encoded values, and faces cut
  // into float would lose the 8 bits that tell the TextureSystem to decode them
  // (oiio_texture's Entry::srgb), so the cross would come out encoded twice.
  OIIO::ImageBuf cross(path);
  if (!cross.read(0, 0, true)) return cross.geterror();
  const int w = cross.spec().width, h = cross.spec().height;
  if (w % 4 != 0 || h % 3 != 0 || w / 4 != h / 3)
    return fmt::format("a cross-layout cube map must be 4 × 3 square faces, got {}×{}", w, h);
  // 8- and 16-bit crosses become PNG faces of the same type and colour space, exactly what six
  // face files of that kind would be; anything else float EXR.
  const OIIO::TypeDesc format = cross.spec().format;
  const bool integer = format == OIIO::TypeDesc::UINT8 || format == OIIO::TypeDesc::UINT16;
  std::filesystem::create_directories(dir);
  const int size = w / 4;
  for (int f = 0; f < 6; ++f) {
    const int x0 = cells[f][0] * size, y0 = cells[f][1] * size;
    OIIO::ImageBuf face = OIIO::ImageBufAlgo::cut(cross, OIIO::ROI(x0, x0 + size, y0, y0 + size));
    files[f] = (dir / (files[f] + (integer ? ".png" : ".exr"))).string();
    if (!integer) face.set_write_format(OIIO::TypeDesc::FLOAT);
    if (!face.write(files[f])) return face.geterror();
  }
  return "";
}

}  // namespace zs::oiio
