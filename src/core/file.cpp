#include "core/file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/error.h"
#include "core/temp_files.h"

namespace zs {

namespace fs = std::filesystem;

void write_file_atomically(const std::string& path, std::string_view contents) {
  static std::atomic<unsigned> counter{0};
  const fs::path target(path);
  const fs::path temp = target.parent_path() /
                        fmt::format(".{}.tmp.{}.{}", target.filename().string(), getpid(), counter++);
  const TempFileGuard guard(temp.string());  // removed if a signal ends the process meanwhile
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.close();
    if (!out) {
      const int why = errno;
      std::error_code ignored;
      fs::remove(temp, ignored);
      // A directory that is not there is the command line's mistake (exit 2), and says so.
      const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
      if (!fs::exists(dir, ignored))
        throw Error(SourceLoc{path}, fmt::format("cannot write the file: there is no directory '{}'",
                                                 dir.string()));
      if (!fs::is_directory(dir, ignored))
        throw Error(SourceLoc{path}, fmt::format("cannot write the file: '{}' is not a directory",
                                                 dir.string()));
      throw Error(SourceLoc{path}, fmt::format("cannot write the file: {}", std::strerror(why)),
                  ErrorKind::runtime);
    }
  }
  std::error_code error;
  fs::rename(temp, target, error);
  if (error) {
    fs::remove(temp, error);
    throw Error(SourceLoc{path}, "cannot write the file: " + error.message(), ErrorKind::runtime);
  }
}

std::string read_file(const std::string& path, std::size_t max_bytes, std::string_view what) {
  const SourceLoc where{path};
  // O_NONBLOCK: opening a FIFO with no writer must not wait; it is refused below anyway.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) fail(where, fmt::format("cannot open {}: {}", what, std::strerror(errno)));
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat info {};
  if (::fstat(fd, &info) != 0) fail(where, fmt::format("cannot read {}: {}", what, std::strerror(errno)));
  if (S_ISDIR(info.st_mode)) fail(where, fmt::format("cannot read {}: it is a directory", what));
  if (!S_ISREG(info.st_mode))
    fail(where, fmt::format("cannot read {}: not a regular file (a FIFO, socket or device)", what));
  const auto too_large = [&] {
    fail(where, fmt::format("{} is larger than the limit of {} MiB", what, max_bytes >> 20));
  };
  if (static_cast<std::size_t>(info.st_size) > max_bytes) too_large();
  std::string bytes(static_cast<std::size_t>(info.st_size), '\0');
  std::size_t have = 0;
  for (;;) {
    if (have == bytes.size()) {
      if (bytes.size() > max_bytes) too_large();
      bytes.resize(std::min(max_bytes + 1, std::max<std::size_t>(4096, bytes.size() * 2)));
    }
    const ssize_t got = ::read(fd, bytes.data() + have, bytes.size() - have);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) fail(where, fmt::format("cannot read {}: {}", what, std::strerror(errno)));
    if (got == 0) break;
    have += static_cast<std::size_t>(got);
  }
  if (have > max_bytes) too_large();
  bytes.resize(have);
  return bytes;
}

std::string base64(std::string_view bytes) {
  static constexpr char alphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += {alphabet[v >> 18], alphabet[(v >> 12) & 63], alphabet[(v >> 6) & 63], alphabet[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    out += {alphabet[v >> 18], alphabet[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += {alphabet[v >> 18], alphabet[(v >> 12) & 63], alphabet[(v >> 6) & 63], '='};
  }
  return out;
}

}  // namespace zs
