#include "image/heatmap.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "image/film.h"
#include "image/image_backend.h"
#include "image/image_io.h"

namespace zs {
namespace {

// Viridis (matplotlib, van der Walt & Smith) at u = 0, 1/8, …, 1, as sRGB-encoded values.
constexpr float viridis_srgb[9][3] = {
    {0.267f, 0.005f, 0.329f}, {0.283f, 0.141f, 0.458f}, {0.254f, 0.265f, 0.530f},
    {0.207f, 0.372f, 0.553f}, {0.164f, 0.471f, 0.558f}, {0.128f, 0.567f, 0.551f},
    {0.135f, 0.659f, 0.518f}, {0.478f, 0.821f, 0.318f}, {0.993f, 0.906f, 0.144f}};

/// Draws `text` at (x, y) in white if a font is available; a missing font only loses the label.
void label(Film& film, int x, int y, const std::string& text) {
  const std::vector<float> coverage =
      image_backend().text_coverage(film.width(), film.height(), x, y, text, 12, "DejaVuSans");
  if (coverage.empty()) return;
  for (int j = 0; j < film.height(); ++j)
    for (int i = 0; i < film.width(); ++i) {
      const float p = coverage[static_cast<size_t>(j) * film.width() + i];
      if (p > 0) {
        auto& c = film.rgba(i, j);
        for (int k = 0; k < 3; ++k) c[k] = c[k] * (1 - p) + p;
      }
    }
}

constexpr int bar_height = 10, label_height = 16;

}  // namespace

std::array<float, 3> viridis(double u) {
  u = std::clamp(std::isnan(u) ? 0.0 : u, 0.0, 1.0) * 8;
  const int i = std::min(7, static_cast<int>(u));
  const float f = static_cast<float>(u - i);
  std::array<float, 3> c;
  for (int k = 0; k < 3; ++k)
    c[k] = srgb_decode(viridis_srgb[i][k] * (1 - f) + viridis_srgb[i + 1][k] * f);
  return c;
}

void write_heatmap(const std::string& path, const std::vector<float>& values, int w, int h,
                   const HeatmapScale& scale, const std::string& caption) {
  const int total_h = h + 4 + bar_height + label_height;
  Film film(w, total_h);
  auto to_unit = [&](double v) {
    if (scale.log) {
      const double lo = std::log10(scale.lo), hi = std::log10(scale.hi);
      return hi > lo ? (std::log10(std::max(v, scale.lo)) - lo) / (hi - lo) : 0.0;
    }
    return scale.hi > scale.lo ? (v - scale.lo) / (scale.hi - scale.lo) : 0.0;
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float v = values[static_cast<size_t>(y) * w + x];
      const auto c = std::isnan(v) ? std::array<float, 3>{0.02f, 0.02f, 0.02f} : viridis(to_unit(v));
      film.rgba(x, y) = {c[0], c[1], c[2], 1};
    }
  for (int y = h + 4; y < h + 4 + bar_height; ++y)
    for (int x = 0; x < w; ++x) {
      const auto c = viridis((x + 0.5) / w);
      film.rgba(x, y) = {c[0], c[1], c[2], 1};
    }
  const int text_y = h + 4 + bar_height + label_height - 3;
  label(film, 2, text_y, fmt::format("{:.3g}", scale.lo));
  const std::string hi = fmt::format("{:.3g}", scale.hi);
  label(film, std::max(0, w - 7 * static_cast<int>(hi.size()) - 2), text_y, hi);
  if (!caption.empty() && w > 200) label(film, w / 2 - 3 * static_cast<int>(caption.size()), text_y, caption);
  write_image(path, film);
}

void write_mask(const std::string& path, const std::vector<int>& classes, int w, int h,
                const std::vector<std::array<float, 3>>& palette) {
  Film film(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const auto& c = palette.at(static_cast<size_t>(classes[static_cast<size_t>(y) * w + x]));
      film.rgba(x, y) = {c[0], c[1], c[2], 1};
    }
  write_image(path, film);
}

}  // namespace zs
