// image/image_file: what every image writer shares — the 8-bit sRGB encoding of a film and
// writing through a temporary file that is synced and renamed over the target
// (docs/architecture.md §4).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/error.h"
#include "image/film.h"

namespace zs {

/// Throws the error of a failed write of `path`: "cannot write 'path': why".
[[noreturn]] void fail_image_write(const std::string& path, const std::string& why,
                                   ErrorKind kind);

/// The film's colour as opaque RGB bytes, row-major from the top-left: clamped to [0, 1]
/// (NaN → 0), sRGB-encoded, rounded to nearest (a film of FilmPlanes::srgb8 holds them).
std::vector<uint8_t> srgb8_rgb(const Film& film);

/// Calls write(temp) with a temporary path beside `path` (hidden, same extension), then syncs
/// the temporary and renames it over `path`. On any failure the temporary is removed and
/// `path` is untouched; failures are reported against `path`.
void write_through_temp(const std::string& path,
                        const std::function<void(const std::string& temp)>& write);

}  // namespace zs
