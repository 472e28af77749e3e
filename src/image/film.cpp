// image/film: storage for the pixels of a render; see film.h.
#include "image/film.h"

#include <sys/mman.h>

#include <cstdlib>
#include <new>
#include <string>

#include "core/error.h"

namespace zs {

namespace {
constexpr size_t kHugePage = size_t{2} << 20;
}

void* allocate_plane(size_t bytes) {
  if (bytes < kHugePage) return ::operator new(bytes);
  const size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* plane = std::aligned_alloc(kHugePage, rounded);
  if (plane == nullptr) throw std::bad_alloc();
  // Advice only: where the kernel has no huge pages the plane is still good.
  (void)madvise(plane, rounded, MADV_HUGEPAGE);
  return plane;
}

void release_plane(void* plane, size_t bytes) noexcept {
  if (bytes < kHugePage)
    ::operator delete(plane);
  else
    std::free(plane);
}

Film::Film(int width, int height, FilmPlanes planes, Fill fill)
    : width_(width), height_(height), planes_(planes) {
  if (width < 0 || height < 0) {
    throw Error(SourceLoc{},
                "invalid film size " + std::to_string(width) + "x" + std::to_string(height),
                ErrorKind::runtime);
  }
  // The planes left out are never allocated: a 1024² PNG render holds 16 MB, not 40.
  const size_t n = pixel_count();
  if (fill == Fill::unset) {
    rgba_.resize(n);
    if (planes.depth) depth_.resize(n);
    if (planes.normal) normal_.resize(n);
    if (planes.evals) evals_.resize(n);
    if (planes.unresolved) unresolved_.resize(n);
    return;
  }
  // A fresh film reads as "every ray missed": transparent black, depth +inf, no normal.
  rgba_.assign(n, {0.0f, 0.0f, 0.0f, 0.0f});
  if (planes.depth) depth_.assign(n, std::numeric_limits<float>::infinity());
  if (planes.normal) normal_.assign(n, {0.0f, 0.0f, 0.0f});
  if (planes.evals) evals_.assign(n, 0.0f);
  if (planes.unresolved) unresolved_.assign(n, 0.0f);
}

}  // namespace zs
