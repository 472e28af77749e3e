// core/temp_files: a temporary registered by TempFileGuard is removed when SIGINT, SIGTERM or
// SIGHUP ends the process, which still dies by that signal; one unregistered again is left.
#include <signal.h>
#include <sys/wait.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/file.h"
#include "core/temp_files.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

/// Forks a child that creates `path` (registered while `registered`), then raises `sig`;
/// returns the child's wait status.
int child_dies_by(int sig, const fs::path& path, bool registered) {
  const pid_t pid = fork();
  if (pid == 0) {
    remove_temp_files_on_signals();
    {
      std::ofstream(path) << "half an image";
      if (registered) {
        const TempFileGuard guard(path.string());
        raise(sig);
      }
      raise(sig);
    }
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

class TempFiles : public testing::TestWithParam<int> {};

TEST_P(TempFiles, RemovedWhenTheSignalEndsTheProcess) {
  const fs::path path = fs::temp_directory_path() /
                        (".zs_temp_test." + std::to_string(getpid()) + "." + std::to_string(GetParam()));
  const int status = child_dies_by(GetParam(), path, /*registered=*/true);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), GetParam());  // the default action still ends it
  EXPECT_FALSE(fs::exists(path));
}

TEST_P(TempFiles, AnUnregisteredFileIsLeftAlone) {
  const fs::path path = fs::temp_directory_path() /
                        ("zs_kept_test." + std::to_string(getpid()) + "." + std::to_string(GetParam()));
  const int status = child_dies_by(GetParam(), path, /*registered=*/false);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_TRUE(fs::exists(path));
  fs::remove(path);
}

INSTANTIATE_TEST_SUITE_P(Signals, TempFiles, testing::Values(SIGINT, SIGTERM, SIGHUP));

// read_file: only regular files, never past the limit, and a FIFO without a writer does not
// block (the test would hang).
TEST(ReadFile, RefusesDevicesFifosDirectoriesAndFilesPastTheLimit) {
  const fs::path dir = fs::temp_directory_path() / ("zs_read_test." + std::to_string(getpid()));
  fs::create_directories(dir);
  auto message = [](const std::string& path, std::size_t limit) {
    try {
      read_file(path, limit, "the scene file");
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::input);
      return e.message();
    }
    return std::string("read");
  };
  EXPECT_EQ(message("/dev/zero", 1 << 20),
            "cannot read the scene file: not a regular file (a FIFO, socket or device)");
  const fs::path fifo = dir / "fifo.toml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(message(fifo.string(), 1 << 20),
            "cannot read the scene file: not a regular file (a FIFO, socket or device)");
  EXPECT_EQ(message(dir.string(), 1 << 20), "cannot read the scene file: it is a directory");
  EXPECT_EQ(message((dir / "missing").string(), 1 << 20),
            "cannot open the scene file: No such file or directory");
  const fs::path big = dir / "big.toml";
  std::ofstream(big) << std::string((1 << 20) + 1, '#');
  EXPECT_EQ(message(big.string(), 1 << 20), "the scene file is larger than the limit of 1 MiB");
  std::ofstream(big) << std::string(1 << 20, '#');  // exactly the limit: read whole
  EXPECT_EQ(read_file(big.string(), 1 << 20).size(), std::size_t{1} << 20);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace zs
