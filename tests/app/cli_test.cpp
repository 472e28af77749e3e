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

CommandResult run_with_environment(const std::string& variables, const std::string& arguments) {
  return test::run_shell(variables + " " + ZS_BINARY + " " + arguments + " 2>&1");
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

/// The JSON text of `key`'s value in --stats output, up to the next ',' or '}' at its level.
std::string stats_value(const std::string& output, const std::string& key) {
  const size_t at = output.find("\"" + key + "\": ");
  if (at == std::string::npos) return "";
  const size_t start = at + key.size() + 4;
  return output.substr(start, output.find_first_of(",}\n", start) - start);
}

TEST(Cli, TuneChangesWhatStatsReport) {
  const fs::path dir = scratch_dir("tune");
  const std::string render = "render " + std::string(ZS_TEST_DIR) + "/scenes/tiny.toml --width 32 --height 24 -o " +
                             (dir / "tiny.png").string() + " --stats";
  const CommandResult plain = run(render);
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  EXPECT_EQ(stats_value(plain.output, "packets"), "\"8x1\"") << plain.output;
  EXPECT_EQ(stats_value(plain.output, "bricks"), "\"auto\"") << plain.output;
  EXPECT_EQ(stats_value(plain.output, "coherent"), "\"on\"") << plain.output;
  // The environment over the defaults, the flag over the environment.
  const CommandResult tuned = run_with_environment(
      "ZS_BRICKS=16 ZS_ROOT_HINTS=0", render + " --tune coherent=off,bricks=0,packets=4x2");
  ASSERT_EQ(tuned.exit_code, 0) << tuned.output;
  EXPECT_EQ(stats_value(tuned.output, "packets"), "\"4x2\"") << tuned.output;
  EXPECT_EQ(stats_value(tuned.output, "bricks"), "0") << tuned.output;
  EXPECT_EQ(stats_value(tuned.output, "coherent"), "\"off\"") << tuned.output;
  EXPECT_EQ(stats_value(tuned.output, "root_hints"), "\"off\"") << tuned.output;
  // And the render did what they say: march-bisect's automatic bricks cut its evaluations.
  EXPECT_GT(std::stol(stats_value(tuned.output, "evaluations")),
            std::stol(stats_value(plain.output, "evaluations")));
  fs::remove_all(dir);
}

TEST(Cli, BadTuneIsAnInputError) {
  const std::string scene = std::string(ZS_TEST_DIR) + "/scenes/tiny.toml -o /tmp/never.png";
  const CommandResult key = run("render " + scene + " --tune brick=8");
  EXPECT_EQ(key.exit_code, 2) << key.output;
  EXPECT_NE(key.output.find("did you mean 'bricks'"), std::string::npos) << key.output;
  const CommandResult env = run_with_environment("ZS_PACKETS=3x2", "render " + scene);
  EXPECT_EQ(env.exit_code, 2) << env.output;
  EXPECT_NE(env.output.find("ZS_PACKETS: error: packets=3x2"), std::string::npos) << env.output;
}

TEST(Cli, InfoPrintsDegreeBoundsAndStrategy) {
  const CommandResult r = run("info " + std::string(ZS_TEST_DIR) + "/scenes/tiny.toml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("polynomial: yes, degree 4"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("polynomial: yes, degree 2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sphere 1.2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("march-bisect"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(", 4 samples per pixel, 2 lights, 2 objects: 2 implicit\n"), std::string::npos) << r.output;
}

TEST(Cli, InfoHeaderCountsMeshesAmongTheObjects) {
  // A floor mesh and a ball: two [[object]]s, one of each kind (issue 19: "1 objects").
  const CommandResult r = run("info " + std::string(ZS_TEST_DIR) + "/scenes/mesh_floor_ball.toml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(", 1 sample per pixel, 1 light, 2 objects: 1 implicit, 1 mesh\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\nmesh '"), std::string::npos) << r.output;
}


TEST(Cli, LipschitzBisectShowsAndChecksTheBoundItEstimated) {
  // tiny.toml's torus (R = 1, r = 0.3) in [±1.35] × [±0.35] × [±1.35]: the largest |∇f| of
  // the estimate's grid is at a corner, ∇f = 4(ρ² + R² − r²)p − 8R²(x, 0, z) with ρ² = 3.7675:
  // (1.35·10.71, 0.35·18.71, 1.35·10.71), |∇f| = 21.4704, estimate 1.5× that = 32.2056.
  const fs::path dir = scratch_dir("lipschitz");
  const CommandResult r = run("render " + std::string(ZS_TEST_DIR) + "/scenes/tiny.toml --width 32 --height 24 "
                              "--strategy lipschitz-bisect --stats -o " + (dir / "tiny.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("estimated 32.21 (largest |grad f| 21.47"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("lipschitz-bisect accuracy=3.88201e-05 max_gradient=32.2056 "), std::string::npos)
      << r.output;
  // The slopes the rays saw stay below the bound the render used: no "max_gradient is 0".
  EXPECT_EQ(r.output.find("may have holes"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("max_gradient is 0"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace zs
