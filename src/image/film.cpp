// image/film: storage for the pixels of a render; see film.h.
#include "image/film.h"

#include <string>

#include "core/error.h"

namespace zs {

Film::Film(int width, int height, FilmPlanes planes)
    : width_(width), height_(height), planes_(planes) {
  if (width < 0 || height < 0) {
    throw Error(SourceLoc{},
                "invalid film size " + std::to_string(width) + "x" + std::to_string(height),
                ErrorKind::runtime);
  }
  // A fresh film reads as "every ray missed": transparent black, depth +inf, no normal.
  // The planes left out are never allocated: a 1024² PNG render zeroes and faults in 16 MB,
  // not 40.
  rgba_.assign(pixel_count(), {0.0f, 0.0f, 0.0f, 0.0f});
  if (planes.depth) depth_.assign(pixel_count(), std::numeric_limits<float>::infinity());
  if (planes.normal) normal_.assign(pixel_count(), {0.0f, 0.0f, 0.0f});
  if (planes.evals) evals_.assign(pixel_count(), 0.0f);
  if (planes.unresolved) unresolved_.assign(pixel_count(), 0.0f);
}

}  // namespace zs
