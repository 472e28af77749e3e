// The zeroset program as a user runs it: bad command lines exit with code 2 (bad files: the
// catalogue in bad_inputs_test.cpp), and a small scene renders to its committed reference.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "../support/run_command.h"

#include "image/compare.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

using test::CommandResult;

CommandResult run(const std::string& arguments) {
  const std::string command = std::string(ZS_BINARY) + " " + arguments + " 2>&1";
  return test::run_shell(command);
}

fs::path scratch_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("zeroset_cli_" + name + "_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir;
}

TEST(Cli, MissingSceneFileIsAnInputError) {
  const CommandResult r = run("render /nonexistent/scene.toml -o /tmp/never.png");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/scene.toml"), std::string::npos) << r.output;
}

TEST(Cli, BadCommandLineValuesExitTwo) {
  const std::string scene = std::string(ZS_TEST_DIR) + "/scenes/tiny.toml";
  EXPECT_EQ(run("render " + scene + " --width -3").exit_code, 2);
  EXPECT_EQ(run("render " + scene + " --samples 0").exit_code, 2);
  EXPECT_EQ(run("frobnicate").exit_code, 2);
  const CommandResult r = run("render " + scene + " --strategy march-bisekt -o /tmp/never.png");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("did you mean 'march-bisect'"), std::string::npos) << r.output;
}

TEST(Cli, UnwritableOutputFailsBeforeRendering) {
  const std::string scene = std::string(ZS_TEST_DIR) + "/scenes/tiny.toml";
  const CommandResult r = run("render " + scene + " -o /nonexistent/dir/out.png");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
  EXPECT_EQ(run("render " + scene + " -o out.bmpx").exit_code, 2);
}

TEST(Cli, TinySceneMatchesItsReference) {
  // The reference was rendered by this program and checked by eye; the tolerance allows a
  // different CPU's last-bit differences at a few silhouette pixels, nothing more.
  const fs::path dir = scratch_dir("tiny");
  const fs::path output = dir / "tiny.png";
  const CommandResult r = run("render " + std::string(ZS_TEST_DIR) + "/scenes/tiny.toml -o " +
                    output.string() + " --stats");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\"evaluations_per_ray\""), std::string::npos) << r.output;
  const CompareResult c = compare_images(output.string(),
                                         std::string(ZS_TEST_DIR) + "/references/tiny.png",
                                         CompareThresholds{.fail = 2.0 / 255, .fail_percent = 0.5});
  EXPECT_TRUE(c.size_matches);
  EXPECT_TRUE(c.passed) << "max error " << c.max_error << ", failing pixels " << c.failing_pixels;
  EXPECT_LT(c.mean_error, 0.5 / 255);
  fs::remove_all(dir);
}

TEST(Cli, InfoPrintsDegreeBoundsAndStrategy) {
  const CommandResult r = run("info " + std::string(ZS_TEST_DIR) + "/scenes/tiny.toml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("polynomial: yes, degree 4"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("polynomial: yes, degree 2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sphere 1.2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("march-bisect"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace zs
