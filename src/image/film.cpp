// image/film: storage for the pixels of a render; see film.h.
#include "image/film.h"

#include <string>

#include "core/error.h"

namespace zs {
namespace {

/// From here up a plane takes a whole huge page (core/pages) rather than 4 KiB pages: a fresh
/// 4 KiB page costs a fault of ~9 µs on this project's VMs (bench/HISTORY.md, "What a page
/// fault costs here"), a 2 MiB one the kernel's clearing of it, 0.05–0.9 ms; at 512 KiB, 128
/// faults (~1.2 ms) against one. A 512² PNG's codes are 768 KiB: 192 faults in the pixel loop.
constexpr size_t kHugePlaneFrom = size_t{512} << 10;
constexpr size_t kHugePage = size_t{2} << 20;

/// Sizes `plane` to n unset elements, on a huge page from kHugePlaneFrom up.
template <class T>
void make_plane(PageVector<T>& plane, size_t n) {
  const size_t bytes = n * sizeof(T);
  if (bytes >= kHugePlaneFrom && bytes < kHugePage)
    plane.reserve((kHugePage + sizeof(T) - 1) / sizeof(T));  // allocate_pages's huge path
  plane.resize(n);
}

}  // namespace

Film::Film(int width, int height, FilmPlanes planes, Fill fill)
    : width_(width), height_(height), planes_(planes) {
  if (width < 0 || height < 0) {
    throw Error(SourceLoc{},
                "invalid film size " + std::to_string(width) + "x" + std::to_string(height),
                ErrorKind::runtime);
  }
  // The planes left out are never allocated: a 1024² PNG render holds 3 MB (sRGB codes), not 40.
  const size_t n = pixel_count();
  if (fill == Fill::unset) {
    if (planes.srgb8) make_plane(srgb8_, n);
    else make_plane(rgba_, n);
    if (planes.depth) make_plane(depth_, n);
    if (planes.normal) make_plane(normal_, n);
    if (planes.evals) make_plane(evals_, n);
    if (planes.unresolved) make_plane(unresolved_, n);
    if (planes.steps) make_plane(steps_, n);
    return;
  }
  // A fresh film reads as "every ray missed": transparent black, depth +inf, no normal.
  if (planes.srgb8) srgb8_.assign(n, {0, 0, 0});
  else rgba_.assign(n, {0.0f, 0.0f, 0.0f, 0.0f});
  if (planes.depth) depth_.assign(n, std::numeric_limits<float>::infinity());
  if (planes.normal) normal_.assign(n, {0.0f, 0.0f, 0.0f});
  if (planes.evals) evals_.assign(n, 0.0f);
  if (planes.unresolved) unresolved_.assign(n, 0.0f);
  if (planes.steps) steps_.assign(n, 0.0f);
}

}  // namespace zs
