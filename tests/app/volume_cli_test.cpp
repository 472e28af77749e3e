// The volume and stereo examples as a user runs them (small sizes), and a bad grid file through
// the program: located in the grid's header, exit code 2, no image written.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <gtest/gtest.h>

#include "../support/run_command.h"

#include "image/image_io.h"
#include "../support/require.h"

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
  const fs::path anaglyph_png = s.dir / "anaglyph.png", pair_png = s.dir / "pair.png";
  CommandResult r = run("render " + example + " -o " + anaglyph_png.string() +
                        " --width 64 --height 48 --samples 1 --no-progress");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The same scene as a pair: two views side by side.
  std::ifstream in(example);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("stereo_output = \"anaglyph\""), 26, "stereo_output = \"pair\"    ");
  std::ofstream(s.dir / "pair.toml") << text;
  r = run("render " + (s.dir / "pair.toml").string() + " -o " + pair_png.string() +
          " --width 64 --height 48 --samples 1 --no-progress --stats");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\"primary_rays\": 6144,"), std::string::npos) << r.output;  // 2·64·48
  const LoadedImage anaglyph = read_image_values(anaglyph_png.string());
  const LoadedImage pair = read_image_values(pair_png.string());
  ASSERT_EQ(anaglyph.width, 64);  // one view wide
  ASSERT_EQ(pair.width, 128);     // two
  ASSERT_EQ(anaglyph.height, 48);
  ASSERT_EQ(pair.height, 48);
  // What the anaglyph is made of (scene-format.md, Stereo): red from the left view, green and
  // blue from the right one, the same renders the pair holds side by side (left on the left).
  auto at = [](const LoadedImage& im, int x, int y, int c) {
    return im.pixels[(static_cast<size_t>(y) * im.width + x) * im.channels + c];
  };
  long differing = 0, red_off = 0, cyan_off = 0;
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) {
      if (at(anaglyph, x, y, 0) != at(pair, x, y, 0)) ++red_off;
      if (at(anaglyph, x, y, 1) != at(pair, 64 + x, y, 1) || at(anaglyph, x, y, 2) != at(pair, 64 + x, y, 2))
        ++cyan_off;
      for (int c = 0; c < 3; ++c)
        if (at(pair, x, y, c) != at(pair, 64 + x, y, c)) {
          ++differing;
          break;
        }
    }
  EXPECT_EQ(red_off, 0);
  EXPECT_EQ(cyan_off, 0);
  // The two views are not one image twice: the beads off the convergence plane move.
  EXPECT_GT(differing, 20);
}

TEST(VolumeCli, VolumeExampleRendersWithVolumeStats) {
  const char* env = std::getenv("ZS_DATA_DIR");
  const fs::path data = env && *env ? fs::path(env) : fs::path(ZS_SOURCE_DIR) / "build" / "data";
  const fs::path skull = data / "cgal" / "images" / "skull_2.9.inr";
  if (!fs::exists(skull)) ZS_SKIP_OR_FAIL("the CGAL skull is absent: run scripts/fetch-data");
  const Scratch s;
  // The example as written, its two relative paths made absolute so it runs from here (and
  // with the data elsewhere, ZS_DATA_DIR).
  std::ifstream in(std::string(ZS_SOURCE_DIR) + "/examples/volume.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto quoted = [](const std::string& path) {
    std::string q(1, '"');
    q += path;
    q += '"';
    return q;
  };
  for (const auto& [from, to] :
       {std::pair{quoted("../build/data/cgal/images/skull_2.9.inr"), quoted(skull.string())},
        std::pair{quoted("meshes/floor.off"), quoted(std::string(ZS_SOURCE_DIR) + "/examples/meshes/floor.off")}}) {
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from << " is no longer in examples/volume.toml";
    text.replace(at, from.size(), to);
  }
  std::ofstream(s.dir / "volume.toml") << text;
  const fs::path out = s.dir / "volume.png";
  const CommandResult r = run("render " + (s.dir / "volume.toml").string() + " -o " + out.string() +
                              " --width 72 --height 42 --samples 1 --stats");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\"volumes\": {\"rays\": "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("{\"name\": \"skull\", \"step\": 0.006}"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"step_doubling_difference\""), std::string::npos);
  // What the image shows: each volume where the camera (section 4, written out here) sees its
  // centre, the background where nothing is. Eye (0, 1.6, 8.2), target (0, 0.55, 0), fov 30.
  const LoadedImage image = read_image_values(out.string());
  ASSERT_EQ(image.width, 72);
  ASSERT_EQ(image.height, 42);
  auto pixel_of = [](glm::dvec3 p) {
    const glm::dvec3 eye(0, 1.6, 8.2), w = glm::normalize(eye - glm::dvec3(0, 0.55, 0));
    const glm::dvec3 u = glm::normalize(glm::cross(glm::dvec3(0, 1, 0), w)), v = glm::cross(w, u);
    const glm::dvec3 q = p - eye;
    const double depth = -glm::dot(q, w), t = std::tan(15 * M_PI / 180);
    const double fx = glm::dot(q, u) / depth, fy = glm::dot(q, v) / depth;
    return glm::ivec2(static_cast<int>((fx / (t * 72.0 / 42) + 1) * 36), static_cast<int>((1 - fy / t) * 21));
  };
  auto brightness = [&](glm::ivec2 p) {
    const size_t i = (static_cast<size_t>(p.y) * image.width + p.x) * image.channels;
    return image.pixels[i] + image.pixels[i + 1] + image.pixels[i + 2];
  };
  // Where nothing is, the background [0.015, 0.018, 0.026] in sRGB codes (within one code);
  // both volumes are far brighter at their centres, the Kummer field left, the skull right.
  const double background = srgb_encode(0.015f) + srgb_encode(0.018f) + srgb_encode(0.026f);
  const glm::ivec2 kummer = pixel_of({-1.45, 0.45, 0}), skull_px = pixel_of({1.55, 0.2, 0});
  EXPECT_LT(kummer.x, 36);
  EXPECT_GT(skull_px.x, 36);
  EXPECT_GT(brightness(kummer), background + 0.3) << kummer.x << "," << kummer.y;
  EXPECT_GT(brightness(skull_px), background + 0.3) << skull_px.x << "," << skull_px.y;
  for (const glm::ivec2 sky : {glm::ivec2(36, 1), glm::ivec2(1, 1), glm::ivec2(70, 1)})
    EXPECT_NEAR(brightness(sky), background, 3.0 / 255) << sky.x << "," << sky.y;
}

}  // namespace
}  // namespace zs
