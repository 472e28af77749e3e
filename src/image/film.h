// image/film: the pixels a render produces — linear RGBA colour plus the AOVs (depth, normal).
// Pure data; written out by image_io, compared by compare. Needs only core.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "core/pages.h"

namespace zs {

/// Which per-pixel planes a film holds besides its colour: a render fills only what its output
/// reads (a PNG needs none of them, an EXR depth and normal, compare and stress all).
struct FilmPlanes {
  bool depth = true;
  bool normal = true;
  bool evals = true;
  bool unresolved = true;
  bool steps = true;
  /// The colour as the 8-bit sRGB codes a PNG or JPEG stores (image/srgb8: clamped, encoded,
  /// rounded), 3 bytes a pixel, instead of linear float RGBA, 16: for a render whose one output
  /// is such a file. Such a film has no linear colour: rgba() must not be called on it.
  bool srgb8 = false;

  static FilmPlanes all() { return {}; }
  static FilmPlanes colour_only() { return {false, false, false, false, false}; }
  /// colour_only with the colour as sRGB codes: what a PNG or JPEG output reads.
  static FilmPlanes srgb8_only() {
    FilmPlanes p = colour_only();
    p.srgb8 = true;
    return p;
  }
  /// Whether the pixel loop counts each pixel's work (evaluations, unresolved spans, steps).
  bool work() const { return evals || unresolved || steps; }
  bool operator==(const FilmPlanes&) const = default;
};

/// A W×H image of linear float RGBA with per-pixel depth (ray t, +inf on a miss), world-space
/// shading normal (0,0,0 on a miss) and the work spent on the pixel. Pixel (0,0) is the top-left.
/// A plane the film was made without reads as it would after a miss everywhere (depth +inf,
/// normal 0, no work); only the planes it holds may be written.
class Film {
 public:
  /// What a new film's pixels hold: what a miss everywhere leaves, or nothing yet (for a
  /// writer that sets every pixel of every plane it holds, as render() does: the pages are then
  /// first touched, and faulted in, by the render's threads instead of serially here).
  enum class Fill { missed, unset };

  Film() = default;
  Film(int width, int height, FilmPlanes planes = FilmPlanes::all(), Fill fill = Fill::missed);

  int width() const { return width_; }
  int height() const { return height_; }
  size_t pixel_count() const { return static_cast<size_t>(width_) * height_; }
  const FilmPlanes& planes() const { return planes_; }

  /// Linear colour and coverage (alpha); not for a film of planes().srgb8.
  std::array<float, 4>& rgba(int x, int y) { return rgba_[index(x, y)]; }
  const std::array<float, 4>& rgba(int x, int y) const { return rgba_[index(x, y)]; }
  /// The 8-bit sRGB codes of the colour (a film of planes().srgb8 only).
  std::array<uint8_t, 3>& srgb8(int x, int y) { return srgb8_[index(x, y)]; }
  const std::array<uint8_t, 3>& srgb8(int x, int y) const { return srgb8_[index(x, y)]; }
  /// All of them, w·h·3 bytes row-major from the top-left (a film of planes().srgb8 only).
  const uint8_t* srgb8_bytes() const {
    static_assert(sizeof(std::array<uint8_t, 3>) == 3, "codes packed as RGB bytes");
    return reinterpret_cast<const uint8_t*>(srgb8_.data());
  }
  float& depth(int x, int y) { return depth_[index(x, y)]; }
  float depth(int x, int y) const {
    return planes_.depth ? depth_[index(x, y)] : std::numeric_limits<float>::infinity();
  }
  std::array<float, 3>& normal(int x, int y) { return normal_[index(x, y)]; }
  const std::array<float, 3>& normal(int x, int y) const {
    static constexpr std::array<float, 3> none{0.0f, 0.0f, 0.0f};
    return planes_.normal ? normal_[index(x, y)] : none;
  }
  /// Field evaluations spent on the pixel (all its rays), for cost heat maps.
  float& evals(int x, int y) { return evals_[index(x, y)]; }
  float evals(int x, int y) const { return planes_.evals ? evals_[index(x, y)] : 0.0f; }
  /// Spans a strategy left undecided in this pixel (tangent contacts), see EvalStats::unresolved.
  float& unresolved(int x, int y) { return unresolved_[index(x, y)]; }
  float unresolved(int x, int y) const {
    return planes_.unresolved ? unresolved_[index(x, y)] : 0.0f;
  }
  /// Strategy steps spent on the pixel (all its rays), as EvalStats::steps counts them.
  float& steps(int x, int y) { return steps_[index(x, y)]; }
  float steps(int x, int y) const { return planes_.steps ? steps_[index(x, y)] : 0.0f; }

 private:
  size_t index(int x, int y) const { return static_cast<size_t>(y) * width_ + x; }

  int width_ = 0;
  int height_ = 0;
  FilmPlanes planes_;
  /// Planes on huge pages (core/pages: a 1024² colour plane is 16 MB, 8 faults instead of
  /// 4096), unset until render() writes them.
  template <class T>
  using Plane = PageVector<T>;

  Plane<std::array<float, 4>> rgba_;
  Plane<std::array<uint8_t, 3>> srgb8_;
  Plane<float> depth_;
  Plane<std::array<float, 3>> normal_;
  Plane<float> evals_;
  Plane<float> unresolved_;
  Plane<float> steps_;
};

}  // namespace zs
