// CGAL's sample volumes (libcgal-demo, INRIMAGE-4), fetched by scripts/fetch-data into
// $ZS_DATA_DIR (default build/data). Skipped when absent. The expectations are the files' own
// bytes, read here independently of the reader.
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "geom/inr_reader.h"
#include "../support/require.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

fs::path images_dir() {
  const char* env = std::getenv("ZS_DATA_DIR");
  const fs::path data = env && *env ? fs::path(env) : fs::path(ZS_SOURCE_DIR) / "build" / "data";
  return data / "cgal" / "images";
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(RealData, SkullGridMatchesItsBytes) {
  const fs::path skull = images_dir() / "skull_2.9.inr";
  if (!fs::exists(skull)) ZS_SKIP_OR_FAIL(skull.string() + " is absent: run scripts/fetch-data");
  const VoxelGrid g = read_inr(skull.string());
  EXPECT_EQ(g.nx, 64);
  EXPECT_EQ(g.ny, 64);
  EXPECT_EQ(g.nz, 64);
  EXPECT_DOUBLE_EQ(g.spacing.x, 3.943050);
  EXPECT_DOUBLE_EQ(g.spacing.z, 3.650790);
  // The file is the 256-byte header and 64³ little-endian floats (CPU=decm).
  const std::string bytes = bytes_of(skull);
  ASSERT_EQ(bytes.size(), 256u + 64u * 64u * 64u * 4u);
  for (size_t i : {0u, 1000u, 131071u, 200000u, 262143u}) {
    float value;
    std::memcpy(&value, bytes.data() + 256 + 4 * i, 4);
    EXPECT_EQ(g.values[i], value) << "voxel " << i;
  }
  float hi = 0;
  for (float v : g.values) hi = std::max(hi, v);
  // The name says the bone surface CGAL meshes is at 2.9: the field must cross it.
  EXPECT_GT(hi, 2.9f);
}

TEST(RealData, SmallCgalGridsOfBothTypes) {
  const fs::path dir = images_dir();
  if (!fs::exists(dir / "12323.inr")) ZS_SKIP_OR_FAIL(dir.string() + " is absent: run scripts/fetch-data");
  // 2 × 2 × 2 unsigned 8-bit voxels: the last 8 bytes of the file.
  const VoxelGrid u8 = read_inr((dir / "12323.inr").string());
  const std::string u8_bytes = bytes_of(dir / "12323.inr");
  ASSERT_EQ(u8.values.size(), 8u);
  for (size_t i = 0; i < 8; ++i)
    EXPECT_EQ(u8.values[i], static_cast<float>(static_cast<unsigned char>(u8_bytes[256 + i])));
  // small-scalar.inr: 2 × 2 × 2 little-endian floats after a 240-byte header (not a multiple
  // of 256, which CGAL accepts too).
  const std::string f32_bytes = bytes_of(dir / "small-scalar.inr");
  ASSERT_EQ(f32_bytes.size(), 240u + 32u);
  const VoxelGrid f32 = read_inr((dir / "small-scalar.inr").string());
  ASSERT_EQ(f32.values.size(), 8u);
  for (size_t i = 0; i < 8; ++i) {
    float value;
    std::memcpy(&value, f32_bytes.data() + 240 + 4 * i, 4);
    EXPECT_EQ(f32.values[i], value) << "voxel " << i;
  }
  EXPECT_EQ(f32.values[0], 6.0f);  // 0x40c00000
}

}  // namespace
}  // namespace zs
