// Tests for geom/inr_reader (INRIMAGE-4 grids) and the trilinear lookup of geom/volume: files
// written byte by byte here parse to the values they hold, and each bad header is reported at
// its line and column in the header text.
#include "geom/inr_reader.h"

#include <cstdint>
#include <cstring>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "geom/volume.h"

namespace zs {
namespace {

const std::string path = "grid.inr";

/// A header with `fields` (one KEY=VALUE per line), padded to `size` bytes.
std::string header(const std::string& fields, size_t size = 256) {
  std::string h = "#INRIMAGE-4#{\n" + fields;
  h.append(size - h.size() - 4, '\n');
  return h + "##}\n";
}

void expect_error(const std::string& bytes, const std::string& part, int line, int column) {
  try {
    parse_inr(bytes, path);
    ADD_FAILURE() << "no error; expected '" << part << "'";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find(part), std::string::npos) << e.what();
    EXPECT_EQ(e.loc().file, path);
    EXPECT_EQ(e.loc().line, line) << e.what();
    EXPECT_EQ(e.loc().column, column) << e.what();
    EXPECT_EQ(e.exit_code(), 2);
  }
}

TEST(InrReader, ReadsUnsigned8BitVoxelsInOrder) {
  // As CGAL writes them: zero-padded dimensions, SCALE and a #GEOMETRY comment line.
  std::string bytes = header("XDIM=002\nYDIM=002\nZDIM=02\nVDIM=1\nTYPE=unsigned fixed\n"
                             "PIXSIZE=8 bits\nSCALE=2**0\nCPU=decm\nVX=100\nVY=50\nVZ=25\n"
                             "#GEOMETRY=CARTESIAN\n");
  const unsigned char voxels[8] = {0, 1, 2, 3, 4, 5, 6, 255};
  bytes.append(reinterpret_cast<const char*>(voxels), 8);
  const VoxelGrid g = parse_inr(bytes, path);
  EXPECT_EQ(g.nx, 2);
  EXPECT_EQ(g.ny, 2);
  EXPECT_EQ(g.nz, 2);
  EXPECT_EQ(g.spacing, glm::dvec3(100, 50, 25));
  EXPECT_EQ(g.at(1, 0, 0), 1.0f);  // x fastest
  EXPECT_EQ(g.at(0, 1, 0), 2.0f);
  EXPECT_EQ(g.at(0, 0, 1), 4.0f);
  EXPECT_EQ(g.at(1, 1, 1), 255.0f);
}

TEST(InrReader, ReadsBigEndianSigned16BitVoxels) {
  std::string bytes = header("XDIM=2\nYDIM=1\nZDIM=1\nTYPE=signed fixed\nPIXSIZE=16 bits\nCPU=sun\n");
  const unsigned char voxels[4] = {0xff, 0xfe, 0x01, 0x00};  // −2 and 256, most significant first
  bytes.append(reinterpret_cast<const char*>(voxels), 4);
  const VoxelGrid g = parse_inr(bytes, path);
  EXPECT_EQ(g.at(0, 0, 0), -2.0f);
  EXPECT_EQ(g.at(1, 0, 0), 256.0f);
  EXPECT_EQ(g.spacing, glm::dvec3(1));  // VX, VY, VZ absent
}

TEST(InrReader, HeadersOfAnyLengthEndAtTheTerminator) {
  // CGAL's small-scalar.inr pads its header to 240 bytes, and CGAL reads it.
  std::string bytes = header("XDIM=1\nYDIM=1\nZDIM=1\nTYPE=float\nPIXSIZE=32 bits\n", 240);
  const float value = 2.5f;
  bytes.append(reinterpret_cast<const char*>(&value), 4);
  EXPECT_EQ(parse_inr(bytes, path).values.at(0), 2.5f);
}

TEST(InrReader, FloatGridsRoundTripThroughFormatInr) {
  VoxelGrid g;
  g.nx = 3;
  g.ny = 2;
  g.nz = 50;  // 300 floats: the header of format_inr is padded to 256 bytes
  g.spacing = {0.5, 2, 3.25};
  for (int i = 0; i < 300; ++i) g.values.push_back(static_cast<float>(i) * 0.37f - 20);
  const std::string bytes = format_inr(g);
  EXPECT_EQ(bytes.size(), 256u + 300u * 4u);
  const VoxelGrid back = parse_inr(bytes, path);
  EXPECT_EQ(back.nx, 3);
  EXPECT_EQ(back.nz, 50);
  EXPECT_EQ(back.spacing, g.spacing);
  EXPECT_EQ(back.values, g.values);
}

TEST(InrReader, BadHeadersAreErrorsAtTheField) {
  const std::string ok = "XDIM=2\nYDIM=1\nZDIM=1\nTYPE=float\nPIXSIZE=32 bits\n";
  const std::string data(8, '\0');
  expect_error("#INRIMAGE-5#{\n", "not an INRIMAGE-4 file", 1, 1);
  expect_error("\x1f\x8b\x08\x00", "gzip-compressed", 0, 0);
  expect_error("#INRIMAGE-4#{\nXDIM=2\n", "header has no end", 1, 1);
  expect_error(header("XDIM=two\nYDIM=1\nZDIM=1\nTYPE=float\nPIXSIZE=32 bits\n") + data,
               "XDIM must be a whole number from 1 to 65536, got 'two'", 2, 6);
  expect_error(header("XDIM=2\nZDIM=1\nTYPE=float\nPIXSIZE=32 bits\n") + data,
               "header has no YDIM", 1, 1);
  expect_error(header(ok + "VDIM=3\n") + data, "VDIM=3: only one value per voxel", 7, 6);
  expect_error(header("XDIM=2\nYDIM=1\nZDIM=1\nTYPE=complex\nPIXSIZE=32 bits\n") + data,
               "TYPE=complex", 5, 6);
  expect_error(header("XDIM=2\nYDIM=1\nZDIM=1\nTYPE=float\nPIXSIZE=16 bits\n") + data,
               "PIXSIZE=16 bits for TYPE=float", 6, 9);
  expect_error(header(ok + "CPU=vax\n") + data, "CPU=vax: byte order unknown", 7, 5);
  expect_error(header(ok + "VX=-1\n") + data, "VX (voxel size) must be a positive number", 7, 4);
  expect_error(header(ok + "garbage\n") + data, "is not KEY=VALUE", 7, 1);
}

TEST(InrReader, WrongVoxelByteCountNamesBothSizes) {
  const std::string h = header("XDIM=2\nYDIM=2\nZDIM=2\nTYPE=float\nPIXSIZE=32 bits\n");
  for (size_t n : {31u, 33u}) {
    try {
      parse_inr(h + std::string(n, '\0'), path);
      ADD_FAILURE() << "no error for " << n << " bytes";
    } catch (const Error& e) {
      EXPECT_NE(e.message().find("need 32 bytes after the 256-byte header, the file has " +
                                 std::to_string(n)),
                std::string::npos)
          << e.what();
      EXPECT_EQ(e.loc().file, path);
    }
  }
}

TEST(Trilinear, ReproducesLinearFieldsAndClampsAtTheFaces) {
  // f = 1 + 2x − y + 3z sampled at the voxel centres of a 4 × 3 × 5 grid over [0,4]×[0,3]×[0,5]
  // (unit cells, centres at half-integers): trilinear interpolation is exact for it.
  VoxelGrid g;
  g.nx = 4;
  g.ny = 3;
  g.nz = 5;
  auto f = [](double x, double y, double z) { return 1 + 2 * x - y + 3 * z; };
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i) g.values.push_back(static_cast<float>(f(i + 0.5, j + 0.5, k + 0.5)));
  const glm::dvec3 lo(0), hi(4, 3, 5);
  for (const glm::dvec3 p : {glm::dvec3(0.5, 0.5, 0.5), glm::dvec3(1.3, 2.2, 4.1),
                             glm::dvec3(3.49, 0.77, 2.5)})
    EXPECT_NEAR(trilinear(g, lo, hi, p), f(p.x, p.y, p.z), 1e-5) << p.x << " " << p.y << " " << p.z;
  // Within half a cell of a face the outer layer holds.
  EXPECT_NEAR(trilinear(g, lo, hi, {0.1, 1.5, 2.5}), f(0.5, 1.5, 2.5), 1e-5);
  EXPECT_NEAR(trilinear(g, lo, hi, {4.0, 3.0, 5.0}), f(3.5, 2.5, 4.5), 1e-5);
}

TEST(TransferFunction, InterpolatesPiecewiseLinearlyAndClamps) {
  const TransferFunction tf({{0, glm::dvec3(0), 0}, {1, glm::dvec3(1, 0, 0), 2}, {3, glm::dvec3(0, 0, 1), 10}});
  EXPECT_DOUBLE_EQ(tf.at(-5).opacity, 0);
  EXPECT_DOUBLE_EQ(tf.at(0.25).opacity, 0.5);
  EXPECT_DOUBLE_EQ(tf.at(0.25).color.r, 0.25);
  EXPECT_DOUBLE_EQ(tf.at(2).opacity, 6);
  EXPECT_DOUBLE_EQ(tf.at(2).color.r, 0.5);
  EXPECT_DOUBLE_EQ(tf.at(2).color.b, 0.5);
  EXPECT_DOUBLE_EQ(tf.at(1).opacity, 2);  // at a point: its values
  EXPECT_DOUBLE_EQ(tf.at(99).opacity, 10);
  EXPECT_DOUBLE_EQ(tf.max_opacity(), 10);
}

}  // namespace
}  // namespace zs
