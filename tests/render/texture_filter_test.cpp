// The texture filters (`filter = "bilinear" | "bicubic" | "closest"`) against texels computed
// here by hand on a 4×4 image the test writes: closest picks the texel, bilinear the weighted
// mean of four, bicubic the uniform cubic B-spline's 4×4 weighted sum; the scene key's default
// and its errors.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <OpenImageIO/imagebuf.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "render/texture.h"
#include "scene/scene_file.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

constexpr int kSize = 4;

/// Texel (x, y) of the test image, x from the left, y from the top: no channel is linear in x
/// or y, so bilinear, bicubic and closest all give different values between texel centres.
glm::dvec3 texel(int x, int y) {
  x = ((x % kSize) + kSize) % kSize;  // periodic, as the lookups wrap
  y = ((y % kSize) + kSize) % kSize;
  const double column[kSize] = {0, 1, 0.25, 0.5}, row[kSize] = {0.5, 0, 1, 0.75};
  return {column[x], row[y], (x + y) % 2 == 0 ? 1.0 : 0.0};
}

struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("zeroset_filter_" + std::to_string(getpid()));
  fs::path image = dir / "texels.exr";
  Scratch() {
    fs::create_directories(dir);
    OIIO::ImageBuf buf(OIIO::ImageSpec(kSize, kSize, 3, OIIO::TypeDesc::FLOAT));
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        const glm::dvec3 c = texel(x, y);
        const float v[3] = {float(c.x), float(c.y), float(c.z)};
        buf.setpixel(x, y, v);
      }
    EXPECT_TRUE(buf.write(image.string())) << buf.geterror();
  }
  ~Scratch() { fs::remove_all(dir); }
};

/// The continuous texel coordinate of s: texel i's centre is at s = (i + 0.5) / size.
double texel_coordinate(double s) { return s * kSize - 0.5; }

glm::dvec3 bilinear(double s, double t) {
  const double x = texel_coordinate(s), y = texel_coordinate(t);
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double a = x - x0, b = y - y0;
  return (1 - a) * (1 - b) * texel(x0, y0) + a * (1 - b) * texel(x0 + 1, y0) +
         (1 - a) * b * texel(x0, y0 + 1) + a * b * texel(x0 + 1, y0 + 1);
}

/// Uniform cubic B-spline weights for the four texels around fraction f (de Boor).
void bspline_weights(double f, double w[4]) {
  w[0] = (1 - f) * (1 - f) * (1 - f) / 6;
  w[1] = (3 * f * f * f - 6 * f * f + 4) / 6;
  w[2] = (-3 * f * f * f + 3 * f * f + 3 * f + 1) / 6;
  w[3] = f * f * f / 6;
}

glm::dvec3 bicubic(double s, double t) {
  const double x = texel_coordinate(s), y = texel_coordinate(t);
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  double wx[4], wy[4];
  bspline_weights(x - x0, wx);
  bspline_weights(y - y0, wy);
  glm::dvec3 sum(0);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) sum += wx[i] * wy[j] * texel(x0 - 1 + i, y0 - 1 + j);
  return sum;
}

glm::dvec3 closest(double s, double t) {
  return texel(static_cast<int>(std::floor(s * kSize)), static_cast<int>(std::floor(t * kSize)));
}

void expect_color(const glm::dvec3& got, const glm::dvec3& want, const std::string& where) {
  // OpenImageIO filters in float: a few ulps of 1.
  EXPECT_NEAR(got.x, want.x, 1e-5) << where;
  EXPECT_NEAR(got.y, want.y, 1e-5) << where;
  EXPECT_NEAR(got.z, want.z, 1e-5) << where;
}

// Texel centres, points between them, and the periodic seam at s = 0.
const double kAt[][2] = {{0.125, 0.125}, {0.375, 0.625}, {0.3, 0.45},  {0.5, 0.5},
                         {0.61, 0.2},    {0.9, 0.8},     {0.02, 0.97}, {0.0, 0.5}};

std::string where(const char* filter, const double (&at)[2]) {
  return std::string(filter) + " at (" + std::to_string(at[0]) + ", " + std::to_string(at[1]) + ")";
}

TEST(TextureFilter, BilinearIsTheWeightedMeanOfFourTexels) {
  Scratch scratch;
  TextureCache textures;
  const int id = textures.open(scratch.image.string(), {});
  for (const auto& at : kAt)
    expect_color(textures.lookup(id, at[0], at[1], TextureWrap::periodic, TextureFilter::bilinear),
                 bilinear(at[0], at[1]), where("bilinear", at));
}

TEST(TextureFilter, ClosestPicksTheTexel) {
  Scratch scratch;
  TextureCache textures;
  const int id = textures.open(scratch.image.string(), {});
  for (const auto& at : kAt) {
    // On a texel edge (s·size whole) two texels are equally close: no answer to hold it to.
    if (at[0] * kSize == std::floor(at[0] * kSize) || at[1] * kSize == std::floor(at[1] * kSize))
      continue;
    expect_color(textures.lookup(id, at[0], at[1], TextureWrap::periodic, TextureFilter::closest),
                 closest(at[0], at[1]), where("closest", at));
  }
}

TEST(TextureFilter, BicubicIsTheCubicBSpline) {
  Scratch scratch;
  TextureCache textures;
  const int id = textures.open(scratch.image.string(), {});
  for (const auto& at : kAt)
    expect_color(textures.lookup(id, at[0], at[1], TextureWrap::periodic, TextureFilter::bicubic),
                 bicubic(at[0], at[1]), where("bicubic", at));
  // A B-spline does not interpolate: at a texel centre it blends in the neighbours (1:4:1).
  EXPECT_GT(std::abs(bicubic(0.375, 0.375).x - texel(1, 1).x), 0.1);
}

TEST(TextureFilter, SceneKeyDefaultsToBilinear) {
  Scratch scratch;
  const std::string scene = (scratch.dir / "scene.toml").string();
  const SceneDesc d = parse_scene_text(R"toml(
[environment]
latlong = "texels.exr"
filter = "closest"
[material.plain]
diffuse = { texture = "texels.exr" }
[material.cubic]
diffuse = { texture = "texels.exr", filter = "bicubic" }
)toml",
                                       scene);
  EXPECT_EQ(d.environment.filter, TextureFilter::closest);
  EXPECT_EQ(d.materials.at("plain").diffuse_texture->filter, TextureFilter::bilinear);
  EXPECT_EQ(d.materials.at("cubic").diffuse_texture->filter, TextureFilter::bicubic);
  EXPECT_EQ(parse_scene_text("[environment]\nlatlong = \"texels.exr\"\n", scene).environment.filter,
            TextureFilter::bilinear);
}

TEST(TextureFilter, UnknownFilterIsALocatedError) {
  Scratch scratch;
  const std::string scene = (scratch.dir / "scene.toml").string();
  auto expect_error = [&](const std::string& text, int line, int column) {
    try {
      parse_scene_text(text, scene);
      ADD_FAILURE() << "no error for " << text;
    } catch (const Error& e) {
      EXPECT_NE(e.message().find("unknown filter 'bilinaer' (did you mean 'bilinear'?)"),
                std::string::npos)
          << e.message();
      EXPECT_EQ(e.loc().line, line) << e.what();
      EXPECT_EQ(e.loc().column, column) << e.what();
      EXPECT_EQ(e.exit_code(), 2);
    }
  };
  expect_error("[material.m]\ndiffuse = { texture = \"texels.exr\", filter = \"bilinaer\" }\n", 2,
               46);
  expect_error("[environment]\nlatlong = \"texels.exr\"\nfilter = \"bilinaer\"\n", 3, 10);
}

}  // namespace
}  // namespace zs
