// The bad-input catalogue (tests/bad_inputs/README.md): every scene file there is run through the
// real zeroset binary, which must exit with code 2, print the error the file's first line
// expects at the place it names, not crash or hang, and leave an existing output file as it was.
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../support/run_command.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

const fs::path catalogue_dir = fs::path(ZS_TEST_DIR) / "bad_inputs";
constexpr int timeout_seconds = 60;

using test::CommandResult;

/// Runs zeroset under coreutils' timeout (exit code 124 when it fires; signals give -1).
CommandResult run_zeroset(const std::string& arguments) {
  const std::string command = "timeout -s KILL " + std::to_string(timeout_seconds) + " " +
                              std::string(ZS_BINARY) + " " + arguments + " 2>&1";
  return test::run_shell(command);
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// "# expect: WHERE: MESSAGE". WHERE is "L:C" (this scene file) or "PATH[:L[:C]]", a file
/// relative to the catalogue; the report must contain "<file>[:L[:C]]: error" and MESSAGE.
struct Expectation {
  std::string located;  ///< the text that must precede ": error"
  std::string message;
};

Expectation read_expectation(const fs::path& scene) {
  std::ifstream in(scene, std::ios::binary);
  std::string first;
  std::getline(in, first);
  const std::string prefix = "# expect: ";
  if (first.rfind(prefix, 0) != 0) return {};
  const std::string rest = first.substr(prefix.size());
  const size_t split = rest.find(": ");
  if (split == std::string::npos) return {};
  const std::string where = rest.substr(0, split);
  Expectation e;
  e.message = rest.substr(split + 2);
  static const std::regex here(R"(\d+:\d+)");
  static const std::regex other(R"(([^:]*[^:0-9][^:]*)((:\d+){0,2}))");
  std::smatch m;
  if (std::regex_match(where, here)) {
    e.located = scene.string() + ":" + where;
  } else if (std::regex_match(where, m, other)) {
    e.located = (catalogue_dir / m[1].str()).string() + m[2].str();
  }
  return e;
}

class BadInput : public testing::TestWithParam<std::string> {};

TEST_P(BadInput, ExitsTwoWithLocatedErrorAndLeavesOutputAlone) {
  const fs::path scene = catalogue_dir / GetParam();
  const Expectation expected = read_expectation(scene);
  ASSERT_FALSE(expected.located.empty()) << scene << " lacks a valid '# expect: WHERE: MESSAGE' line";

  const fs::path dir = fs::temp_directory_path() / ("zeroset_bad_" + scene.stem().string() + "_" +
                                                    std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path output = dir / "existing.png";
  const std::string older = "an older image, not to be touched\n";
  { std::ofstream(output, std::ios::binary) << older; }
  const CommandResult r =
      run_zeroset("render '" + scene.string() + "' -o '" + output.string() + "' --no-progress");
  EXPECT_NE(r.exit_code, 124) << "timed out after " << timeout_seconds << " s";
  EXPECT_NE(r.exit_code, -1) << "killed by a signal (crash):\n" << r.output;
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(expected.located + ": error"), std::string::npos)
      << "expected '" << expected.located << ": error' in:\n" << r.output;
  // Messages name other files by their full path; the expectation names them relative to the
  // catalogue.
  std::string relative = r.output;
  const std::string prefix = catalogue_dir.string() + "/";
  for (size_t at; (at = relative.find(prefix)) != std::string::npos;) relative.erase(at, prefix.size());
  EXPECT_NE(relative.find(expected.message), std::string::npos)
      << "expected '" << expected.message << "' in:\n" << r.output;
  EXPECT_EQ(read_bytes(output), older);
  // Nothing else was written next to it (no temporary left behind).
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

std::vector<std::string> catalogue_scenes() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(catalogue_dir))
    if (entry.path().extension() == ".toml") names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(BadInputCatalogue, HoldsAtLeastFiftyCasesAndEveryFileIsUsed) {
  const std::vector<std::string> scenes = catalogue_scenes();
  EXPECT_GE(scenes.size(), 50u);
  // Every file under the catalogue's subdirectories is named by some scene's text, so no case
  // silently drops out.
  std::string all;
  for (const auto& s : scenes) all += read_bytes(catalogue_dir / s);
  for (const auto& entry : fs::recursive_directory_iterator(catalogue_dir)) {
    if (!entry.is_regular_file() || entry.path().parent_path() == catalogue_dir) continue;
    const std::string relative = fs::relative(entry.path(), catalogue_dir).string();
    // A cube face is named through its pattern, "sky_{face}.png".
    static const std::regex face(R"(_(px|nx|py|ny|pz|nz)\.)");
    const std::string pattern = std::regex_replace(relative, face, "_{face}.");
    EXPECT_TRUE(all.find(relative) != std::string::npos || all.find(pattern) != std::string::npos)
        << relative << " is used by no scene";
  }
}

TEST(BadInputCatalogue, CommandLineSizeAbovePixelLimitIsRefused) {
  // Each side is within 1 … 16384, the product is not: checked after the overrides apply.
  const fs::path dir = fs::temp_directory_path() / ("zeroset_bad_cli_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path output = dir / "existing.png";
  { std::ofstream(output, std::ios::binary) << "older"; }
  const CommandResult r = run_zeroset("render " + std::string(ZS_TEST_DIR) +
                                      "/scenes/tiny.toml --width 16384 --height 8193 -o " +
                                      output.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--width: error: image of 16384 x 8193 pixels"), std::string::npos)
      << r.output;
  EXPECT_EQ(read_bytes(output), "older");
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInput, testing::ValuesIn(catalogue_scenes()),
                         [](const testing::TestParamInfo<std::string>& param) {
                           std::string name = fs::path(param.param).stem().string();
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

}  // namespace
}  // namespace zs
