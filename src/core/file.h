// core/file: whole-file reads and atomic writes (temporary file in the same directory, then
// rename), so no output is ever left half-written.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace zs {

/// Writes `contents` to `path` atomically; throws a runtime zs::Error naming the path on failure.
void write_file_atomically(const std::string& path, std::string_view contents);

/// How much a text input (scene, .jsurf, manifest, results.json) may hold.
constexpr std::size_t kMaxTextFileBytes = std::size_t{16} << 20;

/// How much an image file copied whole (a batch's references, a report's embedded PNG) may hold:
/// more than an uncompressed 8-bit RGBA image of the 2^26-pixel limit.
constexpr std::size_t kMaxImageFileBytes = std::size_t{1} << 30;

/// The bytes of `path`, a regular file of at most `max_bytes` (checked before reading, and again
/// while reading: a file that grows stops at the limit). Anything else — missing, a directory,
/// a FIFO or device such as /dev/zero, too large — throws an input zs::Error at the path whose
/// message names the file as `what` ("the scene file"). The one reader of whole input files.
std::string read_file(const std::string& path, std::size_t max_bytes = kMaxTextFileBytes,
                      std::string_view what = "the file");

/// `bytes` in base64 (RFC 4648), for images embedded in self-contained HTML.
std::string base64(std::string_view bytes);

}  // namespace zs
