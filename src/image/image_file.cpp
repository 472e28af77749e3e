#include "image/image_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <system_error>

#include <tbb/parallel_for.h>

#include "core/temp_files.h"
#include "image/image_io.h"
#include "image/srgb8.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

// Pushes the temporary's bytes to the disk before the rename, so that after a crash the target
// is either the old file or the complete new one, never a renamed empty file.
void sync_file(const std::string& file, const std::string& target) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const std::string why = std::strerror(errno);
    if (fd >= 0) ::close(fd);
    fail_image_write(target, why, ErrorKind::runtime);
  }
  ::close(fd);
}

std::string temp_path_for(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  // Same directory (so the rename stays on one file system), hidden, and ending in the target's
  // extension so OpenImageIO still picks the format from the name.
  // Built by appending: `"." + std::string` trips a false -Wrestrict in GCC 12 (PR 105329).
  std::string name(".");
  name += target.stem().string();
  name += ".tmp.";
  name += std::to_string(::getpid());
  name += ".";
  name += std::to_string(counter.fetch_add(1));
  name += target.extension().string();
  return (target.parent_path() / name).string();
}

}  // namespace

void fail_image_write(const std::string& path, const std::string& why, ErrorKind kind) {
  throw Error(SourceLoc{path}, "cannot write '" + path + "': " + why, kind);
}

std::vector<uint8_t> srgb8_rgb(const Film& film) {
  if (film.planes().srgb8)
    return {film.srgb8_bytes(), film.srgb8_bytes() + film.pixel_count() * 3};
  std::vector<uint8_t> bytes(film.pixel_count() * 3);
  // Rows in parallel: on the way out of a render, with every core idle again.
  tbb::parallel_for(0, film.height(), [&](int y) {
    uint8_t* row = bytes.data() + static_cast<size_t>(y) * film.width() * 3;
    for (int x = 0; x < film.width(); ++x) {
      const auto& c = film.rgba(x, y);
      // OETF after clamping: sRGB is defined on [0, 1], and 8 bits can hold nothing outside it
      // (image/srgb8: the exact code by table, not a pow per channel).
      for (int k = 0; k < 3; ++k) row[3 * x + k] = srgb8(c[k]);
    }
  });
  return bytes;
}

void write_through_temp(const std::string& path,
                        const std::function<void(const std::string& temp)>& write) {
  const std::string temp = temp_path_for(fs::path(path));
  const TempFileGuard guard(temp);  // removed if a signal ends the process meanwhile
  try {
    write(temp);
    sync_file(temp, path);
    std::error_code ec;
    fs::rename(temp, path, ec);
    if (ec) fail_image_write(path, ec.message(), ErrorKind::runtime);
  } catch (...) {
    std::error_code ignored;
    fs::remove(temp, ignored);  // the old target, if any, was never touched
    throw;
  }
}

}  // namespace zs
