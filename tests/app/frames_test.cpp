// Frame sequences: --param sweeps a parameter and --orbit turns the view. Each frame must be
// exactly the image of the scene with that value or view written out by hand.
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../support/run_command.h"

#include "image/image_io.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

int run(const std::string& arguments) {
  const int status =
      std::system((std::string(ZS_BINARY) + " " + arguments + " 2>/dev/null").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("zeroset_frames_" + std::to_string(getpid()));
  Scratch() { fs::create_directories(dir); }
  ~Scratch() { fs::remove_all(dir); }
  std::string path(const std::string& name) const { return (dir / name).string(); }
};

std::string tiny_scene() {
  std::ifstream in(std::string(ZS_TEST_DIR) + "/scenes/tiny.toml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool same_pixels(const std::string& a, const std::string& b) {
  return read_image_values(a).pixels == read_image_values(b).pixels;
}

TEST(Frames, ParamSweepFramesAreTheScenesWithThoseValues) {
  Scratch s;
  const std::string tiny = std::string(ZS_TEST_DIR) + "/scenes/tiny.toml";
  ASSERT_EQ(run("render " + tiny + " -o " + s.path("sweep.png") + " --param r=0.2:0.3:3"), 0);
  for (const char* f : {"sweep_0001.png", "sweep_0002.png", "sweep_0003.png"})
    EXPECT_TRUE(fs::exists(s.dir / f)) << f;
  EXPECT_FALSE(fs::exists(s.dir / "sweep_0004.png"));
  // The middle frame is the scene with r = 0.25, the last the scene as written (r = 0.3).
  std::string text = tiny_scene();
  text.replace(text.find("r = 0.3"), 7, "r = 0.25");
  std::ofstream(s.path("middle.toml")) << text;
  ASSERT_EQ(run("render " + s.path("middle.toml") + " -o " + s.path("middle.png")), 0);
  ASSERT_EQ(run("render " + tiny + " -o " + s.path("last.png")), 0);
  EXPECT_TRUE(same_pixels(s.path("sweep_0002.png"), s.path("middle.png")));
  EXPECT_TRUE(same_pixels(s.path("sweep_0003.png"), s.path("last.png")));
  EXPECT_FALSE(same_pixels(s.path("sweep_0001.png"), s.path("last.png")));
}

TEST(Frames, OrbitStartsAtTheSceneViewAndTurnsAHalfAtTheMiddle) {
  Scratch s;
  const std::string tiny = std::string(ZS_TEST_DIR) + "/scenes/tiny.toml";
  ASSERT_EQ(run("render " + tiny + " -o " + s.path("orbit.png") + " --orbit 2"), 0);
  ASSERT_EQ(run("render " + tiny + " -o " + s.path("plain.png")), 0);
  EXPECT_TRUE(same_pixels(s.path("orbit_0001.png"), s.path("plain.png")));
  // Half a turn about up = +y through the target (0, −0.1, 0): eye (0.5, 2.2, 4) → (−0.5, 2.2, −4).
  std::string text = tiny_scene();
  text.replace(text.find("eye = [0.5, 2.2, 4]"), 19, "eye = [-0.5, 2.2, -4]");
  std::ofstream(s.path("behind.toml")) << text;
  ASSERT_EQ(run("render " + s.path("behind.toml") + " -o " + s.path("behind.png")), 0);
  const LoadedImage a = read_image_values(s.path("orbit_0002.png"));
  const LoadedImage b = read_image_values(s.path("behind.png"));
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  double worst = 0;  // the turned eye is computed, so allow the last bit of rounding
  for (size_t i = 0; i < a.pixels.size(); ++i) worst = std::max(worst, double(std::abs(a.pixels[i] - b.pixels[i])));
  EXPECT_LE(worst, 1.0 / 255 + 1e-6);
}

/// --stats's standard output of `arguments`, one parsed JSON object per line.
std::vector<nlohmann::json> stats_lines(const std::string& arguments, int expected_exit = 0) {
  const test::CommandResult r = test::run_shell(std::string(ZS_BINARY) + " " + arguments + " --stats 2>/dev/null");
  EXPECT_EQ(r.exit_code, expected_exit) << r.output;
  std::vector<nlohmann::json> lines;
  std::istringstream in(r.output);
  for (std::string line; std::getline(in, line);) {
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    EXPECT_FALSE(j.is_discarded()) << "not one JSON object: " << line;
    lines.push_back(j);
  }
  return lines;
}

TEST(Frames, StatsAreOneJsonLinePerFrame) {
  Scratch s;
  const std::string tiny = std::string(ZS_TEST_DIR) + "/scenes/tiny.toml --width 24 --height 18 ";
  // The plain render's statistics: one object over several lines.
  const test::CommandResult plain =
      test::run_shell(std::string(ZS_BINARY) + " render " + tiny + "-o " + s.path("plain.png") + " --stats 2>/dev/null");
  ASSERT_EQ(plain.exit_code, 0);
  const nlohmann::json single = nlohmann::json::parse(plain.output);
  // Three frames of r, the last the scene as written (r = 0.3), whose work is the plain render's.
  const auto sweep = stats_lines("render " + tiny + "-o " + s.path("sweep.png") + " --param r=0.2:0.3:3");
  ASSERT_EQ(sweep.size(), 3u);
  for (size_t k = 0; k < sweep.size(); ++k) {
    EXPECT_EQ(sweep[k]["frame"], k + 1);
    EXPECT_EQ(sweep[k]["frames"], 3);
    EXPECT_EQ(sweep[k]["output"], s.path("sweep_000" + std::to_string(k + 1) + ".png"));
    EXPECT_EQ(sweep[k]["objects"].size(), 2u);
  }
  for (const char* key : {"rays", "hits", "misses", "evaluations", "steps"})
    EXPECT_EQ(sweep[2][key], single[key]) << key;
  EXPECT_NE(sweep[0]["evaluations"], single["evaluations"]);  // a thinner torus: other work
  // An orbit of 4 frames, the first the scene's own view.
  const auto orbit = stats_lines("render " + tiny + "-o " + s.path("orbit.png") + " --orbit 4");
  ASSERT_EQ(orbit.size(), 4u);
  EXPECT_EQ(orbit[3]["frame"], 4);
  for (const char* key : {"rays", "hits", "evaluations"}) EXPECT_EQ(orbit[0][key], single[key]) << key;
}

TEST(Frames, BadSweepsAreInputErrors) {
  Scratch s;
  const std::string tiny = std::string(ZS_TEST_DIR) + "/scenes/tiny.toml";
  EXPECT_EQ(run("render " + tiny + " -o " + s.path("x.png") + " --param r=0.2:0.3"), 2);
  EXPECT_EQ(run("render " + tiny + " -o " + s.path("x.png") + " --param nope=0:1:3"), 2);
  EXPECT_EQ(run("render " + tiny + " -o " + s.path("x.png") + " --param r=0:1:2 --orbit 3"), 2);
  // A catalogue surface's range applies to a sweep.
  std::ofstream(s.path("k.toml")) << "[render]\nwidth = 8\nheight = 8\n[[object]]\nsurface = \"kummer\"\n";
  EXPECT_EQ(run("render " + s.path("k.toml") + " -o " + s.path("k.png") + " --param mu=0:1:2"), 2);
  EXPECT_EQ(run("render " + s.path("k.toml") + " -o " + s.path("k.png") + " --param mu=1:1.5:2"), 0);
  EXPECT_TRUE(fs::exists(s.dir / "k_0002.png"));
}

}  // namespace
}  // namespace zs
