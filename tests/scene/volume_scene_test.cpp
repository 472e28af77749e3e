// Tests for scene/volume_scene and scene/stereo_reader: [[volume]] and the [camera] stereo keys
// parse into the values written, and every bad input is reported at its line:column.
#include "scene/volume_scene.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace zs {
namespace {

const std::string path = "scene.toml";

/// Parses `text` expecting an input error whose message contains `part`, at line:column.
void expect_error(std::string_view text, const std::string& part, int line, int column,
                  const std::string& file = path) {
  try {
    parse_scene_text(text, file);
    ADD_FAILURE() << "no error; expected '" << part << "' at " << line << ":" << column;
  } catch (const Error& e) {
    EXPECT_NE(e.message().find(part), std::string::npos)
        << "message: " << e.message() << "\nexpected to contain: " << part;
    EXPECT_EQ(e.loc().file, file);
    EXPECT_EQ(e.loc().line, line) << e.what();
    EXPECT_EQ(e.loc().column, column) << e.what();
    EXPECT_EQ(e.exit_code(), 2);
  }
}

constexpr std::string_view volume_scene = R"toml([[volume]]
name = "glow"
density = "exp(-a*(x^2 + y^2 + z^2))"
params = { a = 2 }
bounds = { box = [[-1, -1, -1], [1, 1, 1]] }
step = 0.02
shading = "lit"
transfer = [{ density = 0, opacity = 0 },
            { density = 0.5, color = [1, 0.5, 0.25], opacity = 4 }]

[[volume]]
density = "1"
bounds = { sphere = 2 }
transfer = [{ density = 1, opacity = 1 }]
)toml";

TEST(VolumeScene, ReadsEveryKey) {
  const SceneDesc scene = parse_scene_text(volume_scene, path);
  ASSERT_EQ(scene.volumes.size(), 2u);
  const VolumeDesc& v = scene.volumes[0];
  EXPECT_EQ(v.name, "glow");
  EXPECT_EQ(v.density.value, "exp(-a*(x^2 + y^2 + z^2))");
  EXPECT_EQ(v.density.loc.line, 3);
  EXPECT_EQ(v.density.loc.column, 12);  // just inside the quotes
  EXPECT_DOUBLE_EQ(v.params.at("a").value, 2);
  EXPECT_EQ(v.bounds.kind, BoundsDesc::Kind::box);
  ASSERT_TRUE(v.step);
  EXPECT_DOUBLE_EQ(v.step->value, 0.02);
  EXPECT_TRUE(v.lit);
  ASSERT_EQ(v.transfer.size(), 2u);
  EXPECT_DOUBLE_EQ(v.transfer[1].density, 0.5);
  EXPECT_DOUBLE_EQ(v.transfer[1].color.g, 0.5);
  EXPECT_DOUBLE_EQ(v.transfer[1].opacity, 4);
  EXPECT_EQ(v.transfer[0].color, glm::dvec3(1));  // colour defaults to white
  EXPECT_EQ(scene.volumes[1].name, "volume 2");
  EXPECT_FALSE(scene.volumes[1].lit);
  EXPECT_FALSE(scene.volumes[1].step);
}

TEST(VolumeScene, DefaultStepIsTheWorldDiagonalOver256) {
  Scene scene = build_scene(parse_scene_text(volume_scene, path));
  ASSERT_EQ(scene.volumes.size(), 2u);
  EXPECT_DOUBLE_EQ(scene.volumes[0].step(), 0.02);
  // A sphere of radius 2: its enclosing box has the diagonal 4·√3.
  EXPECT_NEAR(scene.volumes[1].step(), 4 * std::sqrt(3.0) / 256, 1e-15);
  // The expression was compiled with its parameter.
  bool nonfinite = false;
  EXPECT_NEAR(scene.volumes[0].density({0.5, 0, 0}, nonfinite), std::exp(-0.5), 1e-15);
  EXPECT_FALSE(nonfinite);
}

TEST(VolumeScene, BadKeysAreErrorsAtTheirPlace) {
  expect_error("[[volume]]\ndensity = \"1\"\ntransfer = [{ density = 0, opacity = 1 }]\n",
               "has no bounds", 1, 1);
  expect_error("[[volume]]\nbounds = { sphere = 1 }\ntransfer = [{ density = 0, opacity = 1 }]\n",
               "needs density = ", 1, 1);
  expect_error("[[volume]]\ndensity = \"1\"\nbounds = { sphere = 1 }\n", "has no transfer function",
               1, 1);
  expect_error("[[volume]]\ndensity = \"1\"\nbounds = { sphere = 1 }\ndensty = 2\n"
               "transfer = [{ density = 0, opacity = 1 }]\n",
               "unknown key 'densty' in [[volume]] (did you mean 'density'?)", 4, 1);
  expect_error("[[volume]]\ndensity = \"1\"\nbounds = { sphere = 1 }\n"
               "transfer = [{ density = 0, opacity = 1 }, { density = 0, opacity = 2 }]\n",
               "transfer densities must increase: 0 follows 0", 4, 43);
  expect_error("[[volume]]\ndensity = \"1\"\nbounds = { sphere = 1 }\n"
               "transfer = [{ density = 0, opacity = -1 }]\n",
               "opacity must not be negative", 4, 38);
  expect_error("[[volume]]\ndensity = \"1\"\nbounds = { sphere = 1 }\n"
               "transfer = [{ density = 0, opacity = 1, color = [1, -1, 0] }]\n",
               "color components must not be negative", 4, 53);
  expect_error("[[volume]]\ndensity = \"1\"\nbounds = { sphere = 1 }\n"
               "transfer = [{ opacity = 1 }]\n",
               "a transfer point needs density", 4, 13);
  expect_error("[[volume]]\ndensity = \"1\"\nbounds = { sphere = 1 }\n"
               "transfer = [{ density = 0, opacity = 1, colour = [1, 1, 1] }]\n",
               "unknown key 'colour' in a transfer point (did you mean 'color'?)", 4, 41);
  expect_error("[[volume]]\ndensity = \"1\"\nbounds = { sphere = 1 }\ntransfer = []\n",
               "non-empty array", 4, 12);
  expect_error("[[volume]]\ndensity = \"1\"\nbounds = { sphere = 1 }\nstep = 0\n"
               "transfer = [{ density = 0, opacity = 1 }]\n",
               "step must be positive", 4, 8);
  expect_error("[[volume]]\ndensity = \"1\"\nbounds = { sphere = 1 }\nstep = 1e-9\n"
               "transfer = [{ density = 0, opacity = 1 }]\n",
               "samples per ray", 4, 8);
  expect_error("[[volume]]\ndensity = \"1\"\nbounds = { sphere = 1 }\nshading = \"phong\"\n"
               "transfer = [{ density = 0, opacity = 1 }]\n",
               "unknown shading 'phong'", 4, 11);
  expect_error("[[volume]]\ngrid = \"missing.inr\"\nbounds = { sphere = 1 }\n"
               "transfer = [{ density = 0, opacity = 1 }]\n",
               "no such file", 2, 8);
  expect_error("[volume]\ndensity = \"1\"\n", "write [[volume]], not [volume]", 1, 1);
}

TEST(VolumeScene, GridCombinationsAreChecked) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("zeroset_volume_scene_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  VoxelGrid grid;
  grid.nx = grid.ny = grid.nz = 2;
  grid.values.assign(8, 1.0f);
  std::ofstream(dir / "g.inr", std::ios::binary) << format_inr(grid);
  const std::string scene = (dir / "scene.toml").string();
  expect_error("[[volume]]\ngrid = \"g.inr\"\ndensity = \"1\"\nbounds = { box = [[0,0,0],[1,1,1]] }\n"
               "transfer = [{ density = 0, opacity = 1 }]\n",
               "both a density expression and a grid", 2, 1, scene);
  expect_error("[[volume]]\ngrid = \"g.inr\"\nbounds = { sphere = 1 }\n"
               "transfer = [{ density = 0, opacity = 1 }]\n",
               "its bounds must be a box", 3, 10, scene);
  expect_error("[[volume]]\ngrid = \"g.inr\"\nparams = { a = 1 }\nbounds = { box = [[0,0,0],[1,1,1]] }\n"
               "transfer = [{ density = 0, opacity = 1 }]\n",
               "'params' applies to density expressions only", 3, 1, scene);
  // A box that stretches the grid out of its voxel proportions is a warning, not an error.
  Scene built = build_scene(parse_scene_text(
      "[[volume]]\ngrid = \"g.inr\"\nbounds = { box = [[0,0,0],[2,1,1]] }\n"
      "transfer = [{ density = 0, opacity = 1 }]\n",
      scene));
  ASSERT_EQ(built.warnings.size(), 1u);
  EXPECT_NE(built.warnings[0].find("stretches it unevenly (by 2×)"), std::string::npos)
      << built.warnings[0];
  std::filesystem::remove_all(dir);
}

TEST(VolumeScene, BadEquationIsAnErrorInsideTheString) {
  try {
    build_scene(parse_scene_text("[[volume]]\ndensity = \"exp(-x^2 +)\"\nbounds = { sphere = 1 }\n"
                                 "transfer = [{ density = 0, opacity = 1 }]\n",
                                 path));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.loc().line, 2);
    EXPECT_EQ(e.loc().column, 22) << e.what();  // the ")" after "+"
  }
}

TEST(StereoCamera, ReadsTheKeysAndDefaults) {
  SceneDesc s = parse_scene_text(
      "[camera]\neye = [0, 0, 9]\nstereo = { separation = 0.065, convergence = 6 }\n"
      "stereo_output = \"anaglyph\"\n",
      path);
  ASSERT_TRUE(s.camera.stereo);
  EXPECT_DOUBLE_EQ(s.camera.stereo->separation, 0.065);
  EXPECT_DOUBLE_EQ(s.camera.stereo->convergence, 6);
  EXPECT_TRUE(s.camera.stereo->anaglyph);
  s = parse_scene_text("[camera]\neye = [0, 0, 9]\nstereo = {}\n", path);
  ASSERT_TRUE(s.camera.stereo);
  EXPECT_DOUBLE_EQ(s.camera.stereo->convergence, 9);  // |target − eye|
  EXPECT_DOUBLE_EQ(s.camera.stereo->separation, 9.0 / 30);
  EXPECT_FALSE(s.camera.stereo->anaglyph);
  EXPECT_FALSE(parse_scene_text("[camera]\neye = [0, 0, 9]\n", path).camera.stereo);
}

TEST(StereoCamera, BadKeysAreErrorsAtTheirPlace) {
  expect_error("[camera]\nstereo_output = \"pair\"\n", "stereo_output needs stereo", 2, 1);
  expect_error("[camera]\nstereo = {}\nstereo_output = \"anaglyf\"\n",
               "unknown stereo_output 'anaglyf' (did you mean 'anaglyph'?)", 3, 17);
  expect_error("[camera]\nstereo = { separation = 0 }\n", "separation must be a positive", 2, 25);
  expect_error("[camera]\nstereo = { convergence = -6 }\n", "convergence must be a positive", 2,
               26);
  expect_error("[camera]\nstereo = { seperation = 0.1 }\n",
               "unknown key 'seperation' in stereo (did you mean 'separation'?)", 2, 12);
  expect_error("[camera]\nstereo = 0.065\n", "expected a table for 'stereo'", 2, 10);
  expect_error("[camera]\nprojection = \"orthographic\"\nstereo = {}\n",
               "stereo needs a perspective camera", 3, 1);
}

}  // namespace
}  // namespace zs
