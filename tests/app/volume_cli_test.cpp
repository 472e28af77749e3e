// The volume and stereo examples as a user runs them (small sizes), and a bad grid file through
// the program: located in the grid's header, exit code 2, no image written.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../support/run_command.h"

#include "image/image_io.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

using test::CommandResult;

CommandResult run(const std::string& arguments) {
  const std::string command = std::string(ZS_BINARY) + " " + arguments + " 2>&1";
  return test::run_shell(command);
}

struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("zeroset_volume_cli_" + std::to_string(getpid()));
  Scratch() { fs::create_directories(dir); }
  ~Scratch() { fs::remove_all(dir); }
};

TEST(VolumeCli, BadGridHeaderIsLocatedInTheGridFile) {
  const Scratch s;
  std::string header = "#INRIMAGE-4#{\nXDIM=64\nYDIM=sixty-four\nZDIM=64\nTYPE=float\n";
  header.append(252 - header.size(), '\n');
  std::ofstream(s.dir / "bad.inr", std::ios::binary) << header << "##}\n";
  std::ofstream(s.dir / "scene.toml")
      << "[[volume]]\ngrid = \"bad.inr\"\nbounds = { box = [[0, 0, 0], [1, 1, 1]] }\n"
         "transfer = [{ density = 0, opacity = 1 }]\n";
  const fs::path out = s.dir / "out.png";
  const CommandResult r = run("render " + (s.dir / "scene.toml").string() + " -o " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.inr:3:6: error: YDIM must be a whole number"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(VolumeCli, StereoExampleRendersAnAnaglyphAndAPair) {
  const Scratch s;
  const std::string example = std::string(ZS_SOURCE_DIR) + "/examples/stereo.toml";
  const fs::path out = s.dir / "stereo.png";
  CommandResult r = run("render " + example + " -o " + out.string() +
                        " --width 64 --height 48 --samples 1 --no-progress");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_image(out.string()).width, 64);  // the anaglyph: one view wide
  // The same scene as a pair: two views side by side.
  std::ifstream in(example);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("stereo_output = \"anaglyph\""), 26, "stereo_output = \"pair\"    ");
  std::ofstream(s.dir / "pair.toml") << text;
  r = run("render " + (s.dir / "pair.toml").string() + " -o " + out.string() +
          " --width 64 --height 48 --samples 1 --no-progress --stats");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_image(out.string()).width, 128);
  EXPECT_NE(r.output.find("\"primary_rays\": 6144,"), std::string::npos) << r.output;  // 2·64·48
}

TEST(VolumeCli, VolumeExampleRendersWithVolumeStats) {
  const char* env = std::getenv("ZS_DATA_DIR");
  const fs::path data = env && *env ? fs::path(env) : fs::path(ZS_SOURCE_DIR) / "build" / "data";
  if (!fs::exists(data / "cgal" / "images" / "skull_2.9.inr"))
    GTEST_SKIP() << "the CGAL skull is absent: run scripts/fetch-data";
  if (env && *env) GTEST_SKIP() << "examples/volume.toml reads the skull from build/data";
  const Scratch s;
  const fs::path out = s.dir / "volume.png";
  const CommandResult r = run("render " + std::string(ZS_SOURCE_DIR) + "/examples/volume.toml -o " +
                              out.string() + " --width 72 --height 42 --samples 1 --stats");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out));
  EXPECT_NE(r.output.find("\"volumes\": {\"rays\": "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("{\"name\": \"skull\", \"step\": 0.006}"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"step_doubling_difference\""), std::string::npos);
}

}  // namespace
}  // namespace zs
