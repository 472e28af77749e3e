// `zeroset gallery` as a user runs it: a small gallery writes its images, contact sheet and a
// self-contained page; a bad id is an input error; headless Chromium loads the page cleanly.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../support/run_command.h"

#include "image/image_io.h"
#include "scene/catalog.h"
#include "../support/require.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

using test::CommandResult;

using test::run_shell;

CommandResult run(const std::string& arguments) {
  return run_shell(std::string(ZS_BINARY) + " " + arguments + " 2>&1");
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::vector<std::string> small_entries = {"sphere", "torus", "kummer"};

/// One gallery of three small surfaces per test process, rendered on first use.
class Gallery : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() /
                        ("zeroset_gallery_" + std::to_string(getpid())));
    fs::remove_all(*dir_);
    std::string ids;
    for (const auto& id : small_entries) ids += id + " ";
    result_ = new CommandResult(run("gallery " + ids + "-o " + dir_->string() + " --size 48"));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete result_;
  }
  static fs::path* dir_;
  static CommandResult* result_;
};

fs::path* Gallery::dir_ = nullptr;
CommandResult* Gallery::result_ = nullptr;

TEST_F(Gallery, WritesEveryImageTheContactSheetAndThePage) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  for (const auto& id : small_entries) {
    const fs::path image = *dir_ / (id + ".png");
    ASSERT_TRUE(fs::exists(image)) << image;
    const LoadedImage loaded = read_image(image.string());
    EXPECT_EQ(loaded.width, 48);
    EXPECT_EQ(loaded.height, 48);
  }
  const LoadedImage sheet = read_image((*dir_ / "contact_sheet.png").string());
  EXPECT_GT(sheet.width, 2 * 48);
  EXPECT_GT(sheet.height, 48);
  EXPECT_TRUE(fs::exists(*dir_ / "index.html"));
  // Nothing temporary is left behind (thumbnails are embedded, atomic writes renamed).
  size_t files = 0;
  for (const auto& f : fs::directory_iterator(*dir_)) {
    EXPECT_NE(f.path().filename().string()[0], '.') << f.path();
    ++files;
  }
  EXPECT_EQ(files, small_entries.size() + 2);
}

TEST_F(Gallery, PageNamesAndLinksEachSurfaceAndNeedsNoNetwork) {
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  const std::string html = slurp(*dir_ / "index.html");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<html lang=\"en\">"), std::string::npos);
  EXPECT_NE(html.find("<meta charset=\"utf-8\">"), std::string::npos);
  EXPECT_NE(html.find("<title>"), std::string::npos);
  for (const auto& id : small_entries) {
    const CatalogEntry entry = load_catalog_entry(id, SourceLoc{"test"});
    EXPECT_NE(html.find(entry.name), std::string::npos) << entry.name;
    EXPECT_NE(html.find("href=\"" + id + ".png\""), std::string::npos) << id;
  }
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(html.find("<sup>2</sup>"), std::string::npos) << "x^2 shown as a superscript";
  EXPECT_NE(html.find("sturm"), std::string::npos) << "the strategy is named";
  EXPECT_NE(html.find("render time"), std::string::npos);
  // Self-contained: nothing is fetched from anywhere but the page's own directory.
  for (const char* remote : {"src=\"http", "src=\"//", "href=\"http", "url(http", "@import"})
    EXPECT_EQ(html.find(remote), std::string::npos) << remote;
}

TEST(GalleryCli, UnknownIdExitsTwoWithAHint) {
  const CommandResult r = run("gallery sphere torsu -o /tmp/zeroset_gallery_never --size 16");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("did you mean 'torus'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists("/tmp/zeroset_gallery_never/sphere.png"));
}

TEST(GalleryCli, ASurfaceThatCannotRenderIsReportedAndTheRestGoesOn) {
  const fs::path dir = fs::temp_directory_path() /
                       ("zeroset_gallery_fail_" + std::to_string(getpid()));
  // Sturm sequences need a polynomial: the gyroid cannot be served, the sphere can.
  const CommandResult r =
      run("gallery sphere gyroid --strategy sturm --size 16 -o " + dir.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("gyroid failed"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir / "sphere.png"));
  EXPECT_FALSE(fs::exists(dir / "gyroid.png"));
  EXPECT_TRUE(fs::exists(dir / "contact_sheet.png"));
  const std::string html = slurp(dir / "index.html");
  EXPECT_NE(html.find("not rendered"), std::string::npos);
  fs::remove_all(dir);
}

/// Debian's chromium, or "" when it is not installed (scripts/setup installs it for CI).
std::string find_chromium() {
  for (const char* candidate : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (access(candidate, X_OK) == 0) return candidate;
  return "";
}

TEST_F(Gallery, HeadlessChromiumLoadsEveryImageWithoutConsoleErrors) {
  const std::string chromium = find_chromium();
  if (chromium.empty()) ZS_SKIP_OR_FAIL("chromium is not installed (scripts/setup installs it)");
  ASSERT_EQ(result_->exit_code, 0) << result_->output;
  const fs::path profile = *dir_ / "chromium-profile";  // fresh: nothing from earlier runs
  const fs::path log = fs::temp_directory_path() /
                       ("zeroset_gallery_chromium_" + std::to_string(getpid()) + ".log");
  // --no-sandbox: the tests may run as root, where Chromium refuses its sandbox. The rest keep
  // it from reaching the network or doing anything but load the page and print its DOM.
  const std::string command =
      "timeout 60 " + chromium +
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
      " --disable-background-networking --disable-component-update --disable-sync"
      " --disable-dev-shm-usage --enable-logging=stderr --v=0 --user-data-dir=" +
      profile.string() + " --dump-dom file://" + (*dir_ / "index.html").string() + " 2>" +
      log.string();
  const CommandResult r = run_shell(command);
  const std::string stderr_text = slurp(log);
  fs::remove(log);
  fs::remove_all(profile);
  ASSERT_EQ(r.exit_code, 0) << "chromium failed:\n" << stderr_text;
  const std::string expected = "data-gallery-check=\"images=" +
                               std::to_string(small_entries.size()) + "/" +
                               std::to_string(small_entries.size()) + " errors=0\"";
  EXPECT_NE(r.output.find(expected), std::string::npos)
      << "expected " << expected << " in the DOM; chromium's log:\n" << stderr_text;
  // The page writes nothing to the console, so any console line is a problem.
  EXPECT_EQ(stderr_text.find("Uncaught"), std::string::npos) << stderr_text;
  EXPECT_EQ(stderr_text.find("CONSOLE"), std::string::npos) << stderr_text;
}

}  // namespace
}  // namespace zs
