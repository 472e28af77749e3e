// image/film: storage for the pixels of a render; see film.h.
#include "image/film.h"

#include <string>

#include "core/error.h"

namespace zs {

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
    if (planes.srgb8) srgb8_.resize(n);
    else rgba_.resize(n);
    if (planes.depth) depth_.resize(n);
    if (planes.normal) normal_.resize(n);
    if (planes.evals) evals_.resize(n);
    if (planes.unresolved) unresolved_.resize(n);
    if (planes.steps) steps_.resize(n);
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
