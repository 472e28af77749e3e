// Environments against images made in the test: six flat-coloured cube faces (as six files and
// as one horizontal cross) and a lat-long map with known colours at the poles and horizon.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "render/environment.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

// +x −x +y −y +z −z, all distinct, exactly representable.
const glm::dvec3 kFace[6] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {0, 1, 1}, {1, 0, 1}};
const char* kFaceName[6] = {"px", "nx", "py", "ny", "pz", "nz"};

struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("zeroset_env_" + std::to_string(getpid()));
  Scratch() { fs::create_directories(dir); }
  ~Scratch() { fs::remove_all(dir); }
};

void write_flat(const fs::path& file, int w, int h, const glm::dvec3& c) {
  OIIO::ImageBuf buf(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT));
  const float value[3] = {float(c.x), float(c.y), float(c.z)};
  OIIO::ImageBufAlgo::fill(buf, value);
  ASSERT_TRUE(buf.write(file.string())) << buf.geterror();
}

void expect_color(const glm::dvec3& got, const glm::dvec3& want, const std::string& what) {
  EXPECT_NEAR(got.x, want.x, 1e-6) << what;
  EXPECT_NEAR(got.y, want.y, 1e-6) << what;
  EXPECT_NEAR(got.z, want.z, 1e-6) << what;
}

/// Each axis direction, and directions just inside each face's edges and corners.
void check_faces(const Environment& env) {
  const glm::dvec3 axis[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int f = 0; f < 6; ++f) {
    expect_color(env.radiance(axis[f]), kFace[f], std::string("axis ") + kFaceName[f]);
    // Tilt towards two other axes by almost 45°: still this face, next to its corner.
    const glm::dvec3 a = axis[(f + 2) % 6], b = axis[(f + 4) % 6];
    expect_color(env.radiance(axis[f] + 0.98 * a + 0.97 * b), kFace[f],
                 std::string("near corner of ") + kFaceName[f]);
    expect_color(env.radiance(axis[f] - 0.99 * a), kFace[f],
                 std::string("near edge of ") + kFaceName[f]);
  }
}

TEST(CubeFace, OpenGLConvention) {
  double s, t;
  EXPECT_EQ(cube_face({1, 0.2, 0.1}, s, t), 0);
  EXPECT_NEAR(s, 0.5 * (-0.1 + 1), 1e-12);  // +x: s from −z
  EXPECT_NEAR(t, 0.5 * (-0.2 + 1), 1e-12);  // t from −y (t = 0 at the top)
  EXPECT_EQ(cube_face({0.1, 1, 0.3}, s, t), 2);
  EXPECT_NEAR(t, 0.5 * (0.3 + 1), 1e-12);   // +y: t from +z
  EXPECT_EQ(cube_face({0, 0, -2}, s, t), 5);
  EXPECT_NEAR(s, 0.5, 1e-12);
  EXPECT_EQ(cube_face({-1, 0.5, 0.5}, s, t), 1);
  EXPECT_EQ(cube_face({0.2, -3, 0.5}, s, t), 3);
  EXPECT_EQ(cube_face({0.2, 0.1, 0.9}, s, t), 4);
}

TEST(Environment, SixFaceFilesGiveExactColours) {
  Scratch scratch;
  for (int f = 0; f < 6; ++f)
    write_flat(scratch.dir / (std::string("sky_") + kFaceName[f] + ".exr"), 16, 16, kFace[f]);
  EnvironmentDesc desc;
  desc.kind = EnvironmentDesc::Kind::cubemap;
  desc.path.value = (scratch.dir / "sky_{face}.exr").string();
  TextureCache textures;
  const Environment env(desc, &textures);
  check_faces(env);
}

TEST(Environment, HorizontalCrossGivesExactColours) {
  Scratch scratch;
  const int size = 16;
  OIIO::ImageBuf cross(OIIO::ImageSpec(4 * size, 3 * size, 3, OIIO::TypeDesc::FLOAT));
  const int cell[6][2] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}};
  for (int f = 0; f < 6; ++f) {
    const float value[3] = {float(kFace[f].x), float(kFace[f].y), float(kFace[f].z)};
    OIIO::ImageBufAlgo::fill(cross, value,
                             OIIO::ROI(cell[f][0] * size, (cell[f][0] + 1) * size,
                                       cell[f][1] * size, (cell[f][1] + 1) * size));
  }
  const fs::path file = scratch.dir / "cross.exr";
  ASSERT_TRUE(cross.write(file.string()));
  EnvironmentDesc desc;
  desc.kind = EnvironmentDesc::Kind::cubemap;
  desc.path.value = file.string();
  TextureCache textures;
  const Environment env(desc, &textures);
  check_faces(env);
}

/// An 8-bit code pattern of face f: a gradient and a checker, so that lookups between texels
/// blend unequal codes and the order of filtering and sRGB decoding shows.
uint8_t face_code(int f, int x, int y, int c) {
  return static_cast<uint8_t>((37 * f + 11 * x + 5 * y + 60 * c + ((x + y) % 2) * 90) % 256);
}

/// sRGB decoding of an 8-bit code written out (IEC 61966-2-1), not the renderer's table.
double srgb_to_linear(int code) {
  const double v = code / 255.0;
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

TEST(Environment, EightBitCrossIsDecodedAsItsSixFaces) {
  Scratch scratch;
  const int size = 8;
  const int cell[6][2] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}};
  OIIO::ImageBuf cross(OIIO::ImageSpec(4 * size, 3 * size, 3, OIIO::TypeDesc::UINT8));
  for (int f = 0; f < 6; ++f) {
    OIIO::ImageBuf face(OIIO::ImageSpec(size, size, 3, OIIO::TypeDesc::UINT8));
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        float v[3];
        for (int c = 0; c < 3; ++c) v[c] = face_code(f, x, y, c) / 255.0f;
        face.setpixel(x, y, v);
        cross.setpixel(cell[f][0] * size + x, cell[f][1] * size + y, v);
      }
    ASSERT_TRUE(face.write((scratch.dir / (std::string("sky_") + kFaceName[f] + ".png")).string()));
  }
  ASSERT_TRUE(cross.write((scratch.dir / "cross.png").string()));
  EnvironmentDesc faces_desc, cross_desc;
  faces_desc.kind = cross_desc.kind = EnvironmentDesc::Kind::cubemap;
  faces_desc.path.value = (scratch.dir / "sky_{face}.png").string();
  cross_desc.path.value = (scratch.dir / "cross.png").string();
  TextureCache textures;
  const Environment faces(faces_desc, &textures), from_cross(cross_desc, &textures);
  // The centre of texel (3, 5) of +z, by closest lookup... and by bilinear at that centre: the
  // decoded code, written out here.
  const glm::dvec3 centre(-1 + 2 * 3.5 / size, 1 - 2 * 5.5 / size, 1);  // +z: s from x, t from −y
  const glm::dvec3 want(srgb_to_linear(face_code(4, 3, 5, 0)), srgb_to_linear(face_code(4, 3, 5, 1)),
                        srgb_to_linear(face_code(4, 3, 5, 2)));
  expect_color(from_cross.radiance(centre), want, "cross, texel centre of +z");
  expect_color(faces.radiance(centre), want, "faces, texel centre of +z");
  // Everywhere else (between texels too), the cross and the six faces agree.
  int checked = 0;
  double largest = 0;
  for (int i = 0; i < 24; ++i)
    for (int j = 0; j < 12; ++j) {
      const double phi = 2 * M_PI * (i + 0.3) / 24, theta = M_PI * (j + 0.4) / 12;
      const glm::dvec3 d(std::sin(theta) * std::cos(phi), std::cos(theta),
                         std::sin(theta) * std::sin(phi));
      expect_color(from_cross.radiance(d), faces.radiance(d), "direction " + std::to_string(i) +
                                                                  "," + std::to_string(j));
      const glm::dvec3 diff = glm::abs(from_cross.radiance(d) - faces.radiance(d));
      largest = std::max({largest, diff.x, diff.y, diff.z});
      ++checked;
    }
  EXPECT_EQ(checked, 288);
  std::printf("largest |cross - six faces| over %d directions: %.3g\n", checked, largest);
}

TEST(Environment, LatLongPolesAndHorizon) {
  // Columns by longitude around +x (s = 1/4), +z (1/2), −x (3/4), −z (0 and 1); the top and
  // bottom eighths are the poles.
  Scratch scratch;
  const int w = 64, h = 32;
  OIIO::ImageBuf image(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT));
  const glm::dvec3 up(1, 1, 1), down(0.25, 0.25, 0.25), px(1, 0, 0), pz(0, 1, 0), nx(0, 0, 1),
      nz(1, 1, 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double s = (x + 0.5) / w;
      glm::dvec3 c = s < 0.125 || s >= 0.875 ? nz : s < 0.375 ? px : s < 0.625 ? pz : nx;
      if (y < h / 8) c = up;
      if (y >= h - h / 8) c = down;
      const float v[3] = {float(c.x), float(c.y), float(c.z)};
      image.setpixel(x, y, v);
    }
  }
  const fs::path file = scratch.dir / "latlong.exr";
  ASSERT_TRUE(image.write(file.string()));
  EnvironmentDesc desc;
  desc.kind = EnvironmentDesc::Kind::latlong;
  desc.path.value = file.string();
  TextureCache textures;
  const Environment env(desc, &textures);
  expect_color(env.radiance({0, 1, 0}), up, "+y pole");
  expect_color(env.radiance({0.01, -1, 0}), down, "-y pole");
  expect_color(env.radiance({1, 0, 0}), px, "+x horizon");
  expect_color(env.radiance({0, 0, 1}), pz, "+z horizon");
  expect_color(env.radiance({-1, 0, 0}), nx, "-x horizon");
  expect_color(env.radiance({0, 0, -1}), nz, "-z horizon");
  // Rotating the environment by 90° about +y brings what was at +z to +x... (R_y(90°) maps
  // +z to +x), so looking along +x now sees the +z colour.
  desc.rotate = 90;
  const Environment turned(desc, &textures);
  expect_color(turned.radiance({1, 0, 0}), pz, "+x after rotate = 90");
}

TEST(Environment, ColourAndIntensity) {
  EnvironmentDesc desc;
  desc.kind = EnvironmentDesc::Kind::color;
  desc.color = {0.2, 0.4, 0.6};
  desc.intensity = 2;
  TextureCache textures;
  const Environment env(desc, &textures);
  expect_color(env.radiance({0.3, -0.2, 1}), {0.4, 0.8, 1.2}, "colour × intensity");
}

TEST(Environment, UnreadableTextureIsAnError) {
  EnvironmentDesc desc;
  desc.kind = EnvironmentDesc::Kind::latlong;
  desc.path.value = "/nonexistent/sky.exr";
  TextureCache textures;
  EXPECT_THROW((Environment{desc, &textures}), Error);
}

}  // namespace
}  // namespace zs
