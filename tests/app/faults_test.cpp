// Faults and extremes of issue 21 driven through the real binary: cameras and lights at the
// edges of double that are still representable render finite pixels with hits; inputs that
// are not regular files, or too large, are refused at once (never read without bound).
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../support/run_command.h"
#include "image/image_io.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

test::CommandResult run(const std::string& arguments) {
  return test::run_shell("timeout -s KILL 60 " + std::string(ZS_BINARY) + " " + arguments + " 2>&1");
}

class Faults : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("zeroset_faults_" +
            std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  fs::path dir_;
};

/// A unit sphere at (0, 0, -5) seen from `camera`, lit by `light`.
std::string sphere_scene(const std::string& camera, const std::string& light) {
  return "[render]\nwidth = 24\nheight = 16\n\n[camera]\n" + camera + "\n\n[[light]]\n" + light +
         "\n\n[[object]]\nname = \"ball\"\nequation = \"x^2 + y^2 + z^2 - 1\"\n"
         "bounds = { sphere = 1.1 }\ntransform = [{ translate = [0, 0, -5] }]\n";
}

TEST_F(Faults, ExtremeButRepresentableCamerasAndLightsRenderFinitePixels) {
  // Each once gave NaN directions (glm::normalize under- or overflows) that Embree aborted on.
  const std::pair<std::string, std::string> cases[] = {
      {"eye = [0, 0, 1e-200]\ntarget = [0, 0, 0]", "position = [2, 6, 3]"},
      {"eye = [0, 0, 1]\ntarget = [0, 0, -5]\nup = [1e-170, 1e-170, 0]", "position = [2, 6, 3]"},
      {"eye = [0, 0, 1]\ntarget = [0, 0, -5]", "direction = [1e-320, 0, -1e-320]"},
  };
  int index = 0;
  for (const auto& [camera, light] : cases) {
    const fs::path scene = dir_ / ("case" + std::to_string(index) + ".toml");
    const fs::path image = dir_ / ("case" + std::to_string(index++) + ".exr");
    std::ofstream(scene) << sphere_scene(camera, light);
    const test::CommandResult r = run("render " + scene.string() + " -o " + image.string());
    ASSERT_EQ(r.exit_code, 0) << camera << "\n" << r.output;
    const LoadedImage exr = read_image_values(image.string());
    const int alpha = exr.channel_index("A");
    ASSERT_GE(alpha, 0);
    int hits = 0;
    for (size_t p = 0; p < exr.pixels.size(); ++p) EXPECT_TRUE(std::isfinite(exr.pixels[p]) ||
                                                              exr.channel_names[p % exr.channels] == "Z")
                                                       << camera << " value " << p;
    for (size_t p = 0; p < static_cast<size_t>(exr.width * exr.height); ++p)
      hits += exr.pixels[p * exr.channels + alpha] > 0;
    // The sphere (radius 1 at distance 5 or 6 on the axis) fills the middle of the view.
    EXPECT_GT(hits, 20) << camera;
  }
}

// Every input at its limit (1e9) and 2 000 lights: the radiance sums past float's range, and
// the film clamps it to a finite bound, counts each clamp in --stats and warns.
TEST_F(Faults, RadianceBeyondFloatIsClampedAtTheFilmAndCounted) {
  std::string scene =
      "[render]\nwidth = 8\nheight = 8\n\n[camera]\neye = [0, 0, 4]\n\n"
      "[material.m]\ndiffuse = [1e9, 1e9, 1e9]\nspecular = [1e9, 1e9, 1e9]\n\n"
      "[[object]]\nname = \"ball\"\nequation = \"x^2 + y^2 + z^2 - 1\"\n"
      "bounds = { sphere = 1.1 }\nmaterial = \"m\"\n";
  for (int i = 0; i < 2000; ++i)
    scene += "\n[[light]]\nposition = [0, 0, 10]\ncolor = [1e9, 1e9, 1e9]\nintensity = 1e9\n";
  const fs::path file = dir_ / "bright.toml", image = dir_ / "bright.exr";
  std::ofstream(file) << scene;
  const test::CommandResult r = run("render " + file.string() + " -o " + image.string() + " --stats");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("colour values were NaN or beyond ±1e+30 and were clamped"),
            std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("\"clamped_radiance\": 0,"), std::string::npos) << r.output;
  const LoadedImage exr = read_image_values(image.string());
  const int red = exr.channel_index("R");
  float brightest = 0;
  for (size_t p = 0; p < static_cast<size_t>(exr.width * exr.height); ++p) {
    const float v = exr.pixels[p * exr.channels + red];
    ASSERT_TRUE(std::isfinite(v)) << "pixel " << p;
    brightest = std::max(brightest, v);
  }
  EXPECT_EQ(brightest, 1e30f);  // the centre saturates at the film's bound
}

TEST_F(Faults, InputsThatAreNotRegularFilesOrTooLargeAreRefused) {
  const fs::path fifo = dir_ / "fifo.toml", fifo_jsurf = dir_ / "fifo.jsurf";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  ASSERT_EQ(mkfifo(fifo_jsurf.c_str(), 0600), 0);
  const fs::path zero_jsurf = dir_ / "zero.jsurf";
  fs::create_symlink("/dev/zero", zero_jsurf);
  const fs::path huge = dir_ / "huge.toml";
  std::ofstream(huge) << std::string((16 << 20) + 1, '#');
  const fs::path out = (dir_ / "out.png");
  const std::string not_regular = "not a regular file (a FIFO, socket or device)";
  const std::pair<std::string, std::string> cases[] = {
      {"render /dev/zero -o " + out.string(), "/dev/zero: error: cannot read the scene file: " + not_regular},
      {"render " + fifo.string() + " -o " + out.string(), fifo.string() + ": error: cannot read the scene file: " + not_regular},
      {"render " + fifo_jsurf.string() + " -o " + out.string(), fifo_jsurf.string() + ": error: cannot read the .jsurf file: " + not_regular},
      {"import " + zero_jsurf.string() + " -o " + (dir_ / "x.toml").string(), zero_jsurf.string() + ": error: cannot read the .jsurf file: " + not_regular},
      {"render " + huge.string() + " -o " + out.string(), huge.string() + ": error: the scene file is larger than the limit of 16 MiB"},
      {"batch " + fifo.string() + " --references " + dir_.string() + " -o " + (dir_ / "b").string(), fifo.string() + ": error: cannot read the manifest: " + not_regular},
  };
  for (const auto& [command, message] : cases) {
    const test::CommandResult r = run(command);
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << command << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(out));
}

// Exit codes and messages: each of these once exited 0 or said too little.
TEST_F(Faults, CommandLineMistakesExitTwoAndSayWhy) {
  const std::string tiny = std::string(ZS_TEST_DIR) + "/scenes/tiny.toml";
  const fs::path jsurf = dir_ / "a.jsurf";
  std::ofstream(jsurf) << "surface_equation=x^2+y^2+z^2-1\n";
  const std::string small = " --width 8 --height 8 -o " + (dir_ / "cmp").string();
  const std::pair<std::string, std::string> cases[] = {
      {"render " + tiny + " -o ''", "--output: an empty path"},
      {"compare " + tiny + " --strategies march-bisect --sweep step=0" + small,
       "--sweep: error: option 'step' of 'march-bisect' must be in [1e-12, 1000000000000], got 0"},
      {"compare " + tiny + " --strategies , --width 8", "--strategies: '--width' is an option, not a name"},
      {"povray " + tiny + " -o " + (dir_ / "no" / "x.pov").string(),
       "x.pov: error: cannot write the file: there is no directory '" + (dir_ / "no").string() + "'"},
      {"import " + jsurf.string() + " -o " + (dir_ / "no" / "x.toml").string(),
       "x.toml: error: cannot write the file: there is no directory '" + (dir_ / "no").string() + "'"},
  };
  for (const auto& [command, message] : cases) {
    const test::CommandResult r = run(command);
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << command << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(fs::current_path() / "tiny.png"));  // `-o ''` wrote nothing
}

// A .jsurf equation continued over backslash lines: the error is at the line and column of the
// file where the offending character is (once 1:2071 on a 31-character line).
TEST_F(Faults, ContinuedJsurfEquationErrorsPointIntoTheirLine) {
  const fs::path jsurf = dir_ / "cont.jsurf";
  std::ofstream(jsurf) << "surface_equation=x^2 + y^2 \\\n    + z^2 - 1 \\\n    + (x *)\n";
  const test::CommandResult r = run("render " + jsurf.string() + " -o " + (dir_ / "c.png").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(jsurf.string() + ":3:11: error: expected an expression after '*'"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\n        + (x *)\n              ^"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace zs
