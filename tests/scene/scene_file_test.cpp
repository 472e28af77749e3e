// Tests for scene/scene_file: a full file parses into the expected values, defaults apply, and
// each bad input is reported with its message and its exact line:column.
#include "scene/scene_file.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "geom/bricks.h"
#include "roots/root_finder.h"
#include "scene/scene.h"

namespace zs {
namespace {

const std::string path = "scene.toml";

SceneDesc parse(std::string_view text) { return parse_scene_text(text, path); }

/// Parses `text` expecting an input error whose message contains `part`, at line:column.
void expect_error(std::string_view text, const std::string& part, int line, int column) {
  try {
    parse(text);
    ADD_FAILURE() << "no error; expected '" << part << "' at " << line << ":" << column;
  } catch (const Error& e) {
    EXPECT_NE(e.message().find(part), std::string::npos)
        << "message: " << e.message() << "\nexpected to contain: " << part;
    EXPECT_EQ(e.loc().file, path);
    EXPECT_EQ(e.loc().line, line) << e.what();
    EXPECT_EQ(e.loc().column, column) << e.what();
    EXPECT_EQ(e.kind(), ErrorKind::input);
    EXPECT_EQ(e.exit_code(), 2);
  }
}

void expect_vec3(const glm::dvec3& v, double x, double y, double z) {
  EXPECT_DOUBLE_EQ(v.x, x);
  EXPECT_DOUBLE_EQ(v.y, y);
  EXPECT_DOUBLE_EQ(v.z, z);
}

void expect_loc(const SourceLoc& loc, int line, int column) {
  EXPECT_EQ(loc.file, path);
  EXPECT_EQ(loc.line, line);
  EXPECT_EQ(loc.column, column);
}

// Line numbers of this text are used below; keep it in step with the expectations.
constexpr std::string_view full_scene = R"([render]
width = 640
height = 480
samples = 8
strategy = { name = "sturm", tolerance = 1e-9, max_iterations = 50 }
background = [0.1, 0.2, 0.3]
tile_size = 32

[camera]
eye = [1, 2, 10.5]
target = [0, 0.5, 0]
up = [0, 1, 0]
fov = 35
projection = "orthographic"
height = 3.5

[[light]]
position = [4, 5, 6]
color = [1, 0.9, 0.8]
intensity = 2

[[light]]
direction = [0, -1, -1]

[material.gold]
diffuse = [0.8, 0.6, 0.2]
specular = [0.5, 0.5, 0.5]
shininess = 60
back = "blue"

[material.blue]
diffuse = [0.1, 0.2, 0.9]
ambient = [0, 0, 0.1]

[[object]]
name = "ball"
equation = "x^2 + y^2 + z^2 - r^2"
params = { r = 1, s = 0.5 }
bounds = { box = [[-2, -2, -2], [2, 2.5, 2]] }
strategy = { name = "march-bisect", step = 0.01 }
material = "gold"

[[object]]
equation = 'x^4 + y^4 + z^4 - 1'
bounds = { sphere = 2.5 }
strategy = "interval"
)";

TEST(SceneFile, FullExampleParsesIntoTheExpectedValues) {
  const SceneDesc scene = parse(full_scene);
  EXPECT_EQ(scene.path, path);

  EXPECT_EQ(scene.render.width, 640);
  EXPECT_EQ(scene.render.height, 480);
  EXPECT_EQ(scene.render.samples, 8);
  EXPECT_EQ(scene.render.tile_size, 32);
  expect_vec3(scene.render.background, 0.1, 0.2, 0.3);
  expect_loc(scene.render.loc, 1, 1);
  EXPECT_EQ(scene.render.strategy.name.value, "sturm");
  expect_loc(scene.render.strategy.name.loc, 5, 21);
  ASSERT_EQ(scene.render.strategy.options.size(), 2u);
  EXPECT_DOUBLE_EQ(scene.render.strategy.options.at("tolerance").value, 1e-9);
  expect_loc(scene.render.strategy.options.at("tolerance").loc, 5, 42);
  EXPECT_DOUBLE_EQ(scene.render.strategy.options.at("max_iterations").value, 50);

  expect_vec3(scene.camera.eye, 1, 2, 10.5);
  expect_vec3(scene.camera.target, 0, 0.5, 0);
  expect_vec3(scene.camera.up, 0, 1, 0);
  EXPECT_DOUBLE_EQ(scene.camera.fov, 35);
  EXPECT_TRUE(scene.camera.orthographic);
  EXPECT_DOUBLE_EQ(scene.camera.height, 3.5);
  expect_loc(scene.camera.loc, 9, 1);

  ASSERT_EQ(scene.lights.size(), 2u);
  EXPECT_FALSE(scene.lights[0].directional);
  expect_vec3(scene.lights[0].position, 4, 5, 6);
  expect_vec3(scene.lights[0].color, 1, 0.9, 0.8);
  EXPECT_DOUBLE_EQ(scene.lights[0].intensity, 2);
  expect_loc(scene.lights[0].loc, 17, 1);
  EXPECT_TRUE(scene.lights[1].directional);
  expect_vec3(scene.lights[1].direction, 0, -1, -1);
  expect_vec3(scene.lights[1].color, 1, 1, 1);
  EXPECT_DOUBLE_EQ(scene.lights[1].intensity, 1);

  ASSERT_EQ(scene.materials.size(), 2u);
  const MaterialDesc& gold = scene.materials.at("gold");
  EXPECT_EQ(gold.name, "gold");
  expect_vec3(gold.diffuse, 0.8, 0.6, 0.2);
  expect_vec3(gold.specular, 0.5, 0.5, 0.5);
  EXPECT_FALSE(gold.ambient.has_value());
  EXPECT_DOUBLE_EQ(gold.shininess, 60);
  ASSERT_TRUE(gold.back.has_value());
  EXPECT_EQ(gold.back->value, "blue");
  expect_loc(gold.back->loc, 29, 8);
  expect_loc(gold.loc, 25, 1);
  const MaterialDesc& blue = scene.materials.at("blue");
  ASSERT_TRUE(blue.ambient.has_value());
  expect_vec3(*blue.ambient, 0, 0, 0.1);
  expect_vec3(blue.specular, 0.4, 0.4, 0.4);
  EXPECT_DOUBLE_EQ(blue.shininess, 40);
  EXPECT_FALSE(blue.back.has_value());

  ASSERT_EQ(scene.objects.size(), 2u);
  const ObjectDesc& ball = scene.objects[0];
  EXPECT_EQ(ball.name, "ball");
  EXPECT_EQ(ball.equation.value, "x^2 + y^2 + z^2 - r^2");
  expect_loc(ball.equation.loc, 37, 13);
  ASSERT_EQ(ball.params.size(), 2u);
  EXPECT_DOUBLE_EQ(ball.params.at("r").value, 1);
  expect_loc(ball.params.at("r").loc, 38, 16);
  EXPECT_DOUBLE_EQ(ball.params.at("s").value, 0.5);
  EXPECT_EQ(ball.bounds.kind, BoundsDesc::Kind::box);
  expect_vec3(ball.bounds.lo, -2, -2, -2);
  expect_vec3(ball.bounds.hi, 2, 2.5, 2);
  expect_loc(ball.bounds.loc, 39, 10);
  ASSERT_TRUE(ball.strategy.has_value());
  EXPECT_EQ(ball.strategy->name.value, "march-bisect");
  EXPECT_DOUBLE_EQ(ball.strategy->options.at("step").value, 0.01);
  ASSERT_TRUE(ball.material.has_value());
  EXPECT_EQ(ball.material->value, "gold");
  expect_loc(ball.loc, 35, 1);

  const ObjectDesc& quartic = scene.objects[1];
  EXPECT_EQ(quartic.name, "object 2");
  EXPECT_EQ(quartic.equation.value, "x^4 + y^4 + z^4 - 1");
  expect_loc(quartic.equation.loc, 44, 13);
  EXPECT_TRUE(quartic.params.empty());
  EXPECT_EQ(quartic.bounds.kind, BoundsDesc::Kind::sphere);
  EXPECT_DOUBLE_EQ(quartic.bounds.radius, 2.5);
  ASSERT_TRUE(quartic.strategy.has_value());
  EXPECT_EQ(quartic.strategy->name.value, "interval");
  EXPECT_TRUE(quartic.strategy->options.empty());
  EXPECT_FALSE(quartic.material.has_value());
}

TEST(SceneFile, DefaultsApplyWhenTablesAreMissing) {
  const SceneDesc scene = parse("");
  const SceneDesc defaults;
  EXPECT_EQ(scene.render.width, defaults.render.width);
  EXPECT_EQ(scene.render.height, defaults.render.height);
  EXPECT_EQ(scene.render.samples, defaults.render.samples);
  EXPECT_EQ(scene.render.tile_size, defaults.render.tile_size);
  EXPECT_EQ(scene.render.strategy.name.value, "march-bisect");
  EXPECT_TRUE(scene.render.strategy.options.empty());
  expect_vec3(scene.render.background, 0.05, 0.05, 0.07);
  expect_vec3(scene.camera.eye, 0, 0, 6);
  expect_vec3(scene.camera.target, 0, 0, 0);
  expect_vec3(scene.camera.up, 0, 1, 0);
  EXPECT_DOUBLE_EQ(scene.camera.fov, 40);
  EXPECT_FALSE(scene.camera.orthographic);
  EXPECT_TRUE(scene.lights.empty());
  EXPECT_TRUE(scene.materials.empty());
  EXPECT_TRUE(scene.objects.empty());
}

TEST(SceneFile, DefaultsApplyToKeysMissingFromAPresentTable) {
  const SceneDesc scene = parse("[render]\nwidth = 320\n[camera]\nfov = 60\n");
  EXPECT_EQ(scene.render.width, 320);
  EXPECT_EQ(scene.render.height, 800);
  EXPECT_EQ(scene.render.samples, 4);
  EXPECT_EQ(scene.render.strategy.name.value, "march-bisect");
  EXPECT_DOUBLE_EQ(scene.camera.fov, 60);
  expect_vec3(scene.camera.eye, 0, 0, 6);
}

TEST(SceneFile, IntegersAreAcceptedWhereNumbersAreExpected) {
  const SceneDesc scene = parse("[camera]\neye = [1, 2.5, 3]\nfov = 45\n");
  expect_vec3(scene.camera.eye, 1, 2.5, 3);
  EXPECT_DOUBLE_EQ(scene.camera.fov, 45);
}

// --- equation locations: the first character inside the quotes ---------------------------------

TEST(SceneFileEquation, BasicStringPointsInsideTheQuotes) {
  const SceneDesc scene =
      parse("[[object]]\n  equation = \"x + y\"\nbounds = { sphere = 1 }\n");
  expect_loc(scene.objects[0].equation.loc, 2, 15);
}

TEST(SceneFileEquation, LiteralStringPointsInsideTheQuotes) {
  const SceneDesc scene = parse("[[object]]\nequation='x + y'\nbounds = { sphere = 1 }\n");
  expect_loc(scene.objects[0].equation.loc, 2, 11);
}

TEST(SceneFileEquation, MultiLineStringStartingWithANewlinePointsAtTheNextLine) {
  const SceneDesc scene =
      parse("[[object]]\nequation = \"\"\"\nx^2 + y^2 - 1\"\"\"\nbounds = { sphere = 1 }\n");
  EXPECT_EQ(scene.objects[0].equation.value, "x^2 + y^2 - 1");
  expect_loc(scene.objects[0].equation.loc, 3, 1);
}

TEST(SceneFileEquation, MultiLineStringOnOneLinePointsAfterTheDelimiter) {
  const SceneDesc scene =
      parse("[[object]]\nequation = \"\"\"x - 1\"\"\"\nbounds = { sphere = 1 }\n");
  expect_loc(scene.objects[0].equation.loc, 2, 15);
}

TEST(SceneFileEquation, MultiLineLiteralStringWithCrLfPointsAtTheNextLine) {
  const SceneDesc scene =
      parse("[[object]]\r\nequation = '''\r\nx - 1'''\r\nbounds = { sphere = 1 }\r\n");
  EXPECT_EQ(scene.objects[0].equation.value, "x - 1");
  expect_loc(scene.objects[0].equation.loc, 3, 1);
}

TEST(SceneFileEquation, LineContinuationIsSkippedToTheFirstKeptCharacter) {
  const SceneDesc scene =
      parse("[[object]]\nequation = \"\"\"\\\n    x - 1\"\"\"\nbounds = { sphere = 1 }\n");
  EXPECT_EQ(scene.objects[0].equation.value, "x - 1");
  expect_loc(scene.objects[0].equation.loc, 3, 5);
}

TEST(SceneFileEquation, ColumnsCountCodePointsLikeToml) {
  // "é" is two bytes but one column; a byte order mark is not a column.
  const SceneDesc scene = parse(
      "\xEF\xBB\xBF[[object]]\nparams = { \"\xC3\xA9\" = 1 }\nequation = \"x\"\n"
      "bounds = { sphere = 1 }\n");
  expect_loc(scene.objects[0].params.at("\xC3\xA9").loc, 2, 18);
  // An array of inline tables is an [[object]] too.
  const SceneDesc accented = parse(
      "\xEF\xBB\xBFobject = [{ name = \"caf\xC3\xA9\", equation = \"x\", bounds = { sphere = 1 } }]\n");
  EXPECT_EQ(accented.objects[0].name, "caf\xC3\xA9");
  expect_loc(accented.objects[0].equation.loc, 1, 40);
}

// --- bad inputs: message and exact line:column ---------------------------------------------------

TEST(SceneFileErrors, SyntaxError) {
  expect_error("[render]\nwidth = [1, 2\nheight = 3\n", "TOML syntax error", 3, 1);
  expect_error("[render]\nwidth = \n", "expected value", 2, 9);
}

TEST(SceneFileErrors, UnknownKeyWithDidYouMean) {
  expect_error("[render]\nwidth = 10\n  widht = 800\n",
               "unknown key 'widht' in [render] (did you mean 'width'?)", 3, 3);
  expect_error("[camera]\nfov = 30\nzebra = 1\n", "unknown key 'zebra' in [camera]", 3, 1);
}

TEST(SceneFileErrors, FirstUnknownKeyInFileOrderIsReported) {
  // A toml::table iterates alphabetically; 'zz' comes first in the file.
  expect_error("[[light]]\nposition = [0, 0, 1]\nzz = 1\naa = 2\n", "unknown key 'zz'", 3, 1);
}

TEST(SceneFileErrors, UnknownTable) {
  expect_error("[rendr]\nwidth = 10\n", "unknown table 'rendr' (did you mean 'render'?)", 1, 2);
  expect_error("[[objet]]\nequation = \"x\"\n", "unknown table 'objet' (did you mean 'object'?)",
               1, 3);
  expect_error("width = 10\n", "unknown top-level key 'width'", 1, 1);
}

TEST(SceneFileErrors, NotSupportedYet) {
  expect_error("[environment]\nlatlong = \"no/such/sky.exr\"\n", "cannot read", 2, 11);
  expect_error("[environment]\ncolor = [1, 1, 1]\nlatlong = \"x.exr\"\n", "cannot read", 3, 11);
  expect_error("[environment]\nintensity = 2\n", "exactly one of color, latlong, cubemap", 1, 1);
  expect_error("[environment]\ncolour = [1, 1, 1]\n", "did you mean 'color'", 2, 1);
  expect_error("[[object]]\nsurface = \"kumer\"\n", "unknown surface 'kumer' (did you mean 'kummer'?)",
               2, 11);
  expect_error("[[object]]\nequation = \"x\"\nbounds = { sphere = 1 }\nmesh = \"bunny.off\"\n",
               "cannot read", 4, 8);
  expect_error("[[object]]\nshading = \"flat\"\nequation = \"x\"\nbounds = { sphere = 1 }\n",
               "'shading' applies to mesh objects only", 2, 11);
  expect_error("[material.m]\ndiffuse = { texture = \"nowhere.png\" }\n", "cannot read", 2, 23);
  expect_error("[material.m]\ndiffuse = { colour = 1 }\n", "needs texture", 2, 11);
}

TEST(SceneFileErrors, WrongType) {
  expect_error("[camera]\nfov = \"wide\"\n", "expected a number for 'fov', got string", 2, 7);
  expect_error("[camera]\neye = [0, \"a\", 1]\n", "expected a number for 'eye', got string", 2, 11);
  expect_error("[camera]\neye = [0, 1]\n", "expected 3 numbers", 2, 7);
  expect_error("[render]\nbackground = 1\n", "expected an array of 3 numbers for 'background'", 2,
               14);
  expect_error("render = 3\n", "expected a table for 'render', got integer", 1, 10);
  expect_error("[light]\nposition = [0, 0, 1]\n", "write [[light]], not [light]", 1, 1);
  expect_error("[camera]\nfov = nan\n", "expected a finite number for 'fov'", 2, 7);
}

TEST(SceneFileErrors, FloatWidth) {
  expect_error("[render]\nwidth = 800.5\n", "expected an integer for 'width', got float", 2, 9);
}

TEST(SceneFileErrors, NegativeHeight) {
  expect_error("[render]\nheight = -5\n", "height must be at least 1 pixel, got -5", 2, 10);
  expect_error("[render]\nwidth = 0\n", "width must be at least 1 pixel, got 0", 2, 9);
}

TEST(SceneFileErrors, AbsurdWidth) {
  expect_error("[render]\nwidth = 100000\n", "absurd resolution", 2, 9);
  EXPECT_EQ(parse("[render]\nwidth = 16384\n").render.width, 16384);
}

TEST(SceneFileErrors, SamplesAndTileSizeOutOfRange) {
  expect_error("[render]\nsamples = 0\n", "samples must be between 1 and 1024, got 0", 2, 11);
  expect_error("[render]\ntile_size = 257\n", "tile_size must be between 1 and 256", 2, 13);
}

TEST(SceneFileErrors, FovAndHeightOutOfRange) {
  expect_error("[camera]\nfov = 180\n", "fov must be between 0 and 180", 2, 7);
  expect_error("[camera]\nfov = 0\n", "fov must be between 0 and 180", 2, 7);
  expect_error("[camera]\nheight = 0\n", "height must be positive", 2, 10);
  expect_error("[camera]\nprojection = \"orthograpic\"\n",
               "unknown projection 'orthograpic' (did you mean 'orthographic'?)", 2, 14);
}

TEST(SceneFileErrors, MissingBounds) {
  expect_error("[[object]]\nname = \"foo\"\nequation = \"x\"\n",
               "object 'foo' has no bounds: add bounds = { box = [[-2,-2,-2],[2,2,2]] } or "
               "{ sphere = 2 }",
               1, 1);
}

TEST(SceneFileErrors, MissingEquation) {
  expect_error("[[object]]\nname = \"foo\"\nbounds = { sphere = 1 }\n",
               "object 'foo' has no equation", 1, 1);
  expect_error("[[object]]\nequation = \"x\"\nbounds = { sphere = 1 }\n[[object]]\n",
               "object 2 has no equation", 4, 1);
}

TEST(SceneFileErrors, BothBoxAndSphere) {
  expect_error(
      "[[object]]\nequation = \"x\"\nbounds = { box = [[0, 0, 0], [1, 1, 1]], sphere = 2 }\n",
      "both a box and a sphere", 3, 10);
  expect_error("[[object]]\nequation = \"x\"\nbounds = {}\n", "bounds needs box", 3, 10);
  expect_error("[[object]]\nequation = \"x\"\nbounds = { spehre = 2 }\n",
               "unknown key 'spehre' in bounds (did you mean 'sphere'?)", 3, 12);
}

TEST(SceneFileErrors, BoxLowNotBelowHigh) {
  expect_error("[[object]]\nequation = \"x\"\nbounds = { box = [[0, 2, 0], [1, 1, 1]] }\n",
               "y: 2 is not below 1", 3, 18);
  expect_error("[[object]]\nequation = \"x\"\nbounds = { box = [[0, 0, 0], [1, 1, 0]] }\n",
               "z: 0 is not below 0", 3, 18);
  expect_error("[[object]]\nequation = \"x\"\nbounds = { sphere = -1 }\n",
               "sphere radius must be positive", 3, 21);
}

TEST(SceneFileErrors, UnknownMaterialWithDidYouMean) {
  expect_error("[material.blue]\n[[object]]\nequation = \"x\"\nbounds = { sphere = 1 }\n"
               "material = \"bleu\"\n",
               "unknown material 'bleu' (did you mean 'blue'?)", 5, 12);
  expect_error("[material.blue]\nback = \"bleu\"\n",
               "unknown material 'bleu' (did you mean 'blue'?)", 2, 8);
  expect_error("[[object]]\nequation = \"x\"\nbounds = { sphere = 1 }\nmaterial = \"gold\"\n",
               "unknown material 'gold' (no [material.NAME] table is defined)", 4, 12);
}

TEST(SceneFileErrors, MaterialsMustBeNamedTables) {
  expect_error("[material]\ndiffuse = [1, 1, 1]\n", "materials are written [material.NAME]", 2,
               1);
  expect_error("[material.red]\ndiffuse = [1, -0.5, 0]\n",
               "diffuse components must not be negative, got -0.5", 2, 15);
}

TEST(SceneFileErrors, LightWithBothPositionAndDirection) {
  expect_error("[[light]]\nposition = [0, 1, 0]\ndirection = [0, -1, 0]\n", "not both", 3, 1);
  expect_error("[[light]]\ncolor = [1, 1, 1]\n", "a light needs position", 1, 1);
  expect_error("[[light]]\ndirection = [0, 0, 0]\n", "light direction is zero", 2, 13);
  expect_error("[[light]]\nposition = [0, 1, 0]\nintensity = -1\n",
               "intensity must not be negative", 3, 13);
}

TEST(SceneFileErrors, EyeEqualsTarget) {
  expect_error("\n[camera]\neye = [1, 2, 3]\ntarget = [1, 2, 3]\n",
               "camera eye and target are the same point", 2, 1);
  expect_error("[camera]\neye = [0, 5, 0]\ntarget = [0, 0, 0]\n",
               "is parallel to the view direction", 1, 1);
}

TEST(SceneFileErrors, StrategyTableWithNonNumericOption) {
  expect_error("[render]\nstrategy = { name = \"march-bisect\", step = \"small\" }\n",
               "expected a number for strategy option 'step', got string", 2, 44);
  expect_error("[render]\nstrategy = { step = 0.1 }\n", "strategy table has no name", 2, 12);
  expect_error("[render]\nstrategy = 3\n", "expected a strategy name or a table", 2, 12);
  expect_error("[[object]]\nequation = \"x\"\nbounds = { sphere = 1 }\nstrategy = \"\"\n",
               "the strategy name is empty", 4, 12);
}

TEST(SceneFileErrors, ParamsMustBeNumbers) {
  expect_error("[[object]]\nequation = \"x\"\nbounds = { sphere = 1 }\nparams = { r = true }\n",
               "expected a number for parameter 'r', got boolean", 4, 16);
}

TEST(SceneFileErrors, ErrorsCarryTheSourceLineAsExcerpt) {
  try {
    parse("[render]\n\twidth = 0\n");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.excerpt(), " width = 0");
    EXPECT_EQ(e.excerpt_column(), 10);
    EXPECT_NE(e.report().find("scene.toml:2:10: error: width must be at least 1"),
              std::string::npos)
        << e.report();
  }
}

// --- reading files --------------------------------------------------------------------------------

TEST(SceneFileRead, MissingFileNamesThePath) {
  const std::string missing = "/nonexistent/dir/nope.toml";
  try {
    read_scene_file(missing);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.loc().file, missing);
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
    EXPECT_NE(e.message().find("cannot open"), std::string::npos) << e.message();
  }
}

TEST(SceneFileRead, DirectoryIsAnError) {
  const std::string dir = std::filesystem::temp_directory_path().string();
  EXPECT_THROW(read_scene_file(dir), Error);
}

TEST(SceneFileRead, ReadsAFileAndLocatesErrorsInIt) {
  const auto file = std::filesystem::temp_directory_path() / "zs_scene_file_test.toml";
  {
    std::ofstream out(file);
    out << "[render]\nwidth = 320\n[camera]\nfov = 200\n";
  }
  try {
    read_scene_file(file.string());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.loc().file, file.string());
    EXPECT_EQ(e.loc().line, 4);
    EXPECT_EQ(e.loc().column, 7);
  }
  {
    std::ofstream out(file);
    out << "[render]\nwidth = 320\n";
  }
  EXPECT_EQ(read_scene_file(file.string()).render.width, 320);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace zs

namespace zs {
namespace {

TEST(SceneBuild, LongEquationsGetCoarserAutomaticBricks) {
  // A long sum (one add and one mul per term): classified at the resolution the budget allows
  // (geom/bricks, automatic_brick_resolution), not at march-bisect's 64³.
  std::string sum = "x^2 + y^2 + z^2 - 1";
  for (int n = 1; n <= 900; ++n) sum += " + " + std::to_string(n) + "e-9*x*y*z*x";
  const std::string text = "[render]\nstrategy = \"march-bisect\"\n[[object]]\nequation = \"" +
                           sum + "\"\nbounds = { sphere = 1.5 }\n";
  const Scene scene = build_scene(parse_scene_text(text, "long.toml"));
  const ImplicitObject& object = *scene.objects.at(0);
  ASSERT_NE(object.bricks(), nullptr);
  EXPECT_GT(object.field().size(), 2000u);
  EXPECT_EQ(object.bricks()->resolution(),
            automatic_brick_resolution(find_strategy("march-bisect"), Precision::double_,
                                       object.field().size()));
  EXPECT_LE(object.bricks()->resolution(), 32);
}

}  // namespace
}  // namespace zs
