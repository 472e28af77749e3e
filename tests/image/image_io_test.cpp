// tests/image: writing films as PNG/JPEG/EXR and reading them back, atomic replacement, and the
// sRGB transfer functions.
#include "image/image_io.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"

namespace zs {
namespace {

namespace fs = std::filesystem;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

/// A fresh directory under the system temp directory, removed with everything in it.
struct TempDir {
  fs::path path;
  TempDir() {
    static std::atomic<int> counter{0};
    path = fs::temp_directory_path() /
           ("zs_image_io_test." + std::to_string(::getpid()) + "." + std::to_string(counter++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(path)) names.push_back(entry.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }
};

// The sRGB OETF straight from IEC 61966-2-1, independent of the code under test.
double reference_encode(double linear) {
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void put(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// ---- sRGB -----------------------------------------------------------------------------------

TEST(Srgb, DecodeInvertsEncode) {
  for (int i = 0; i <= 10000; ++i) {
    const float x = static_cast<float>(i) / 10000.0f;
    EXPECT_NEAR(srgb_decode(srgb_encode(x)), x, 1e-6) << "x = " << x;
    EXPECT_NEAR(srgb_encode(srgb_decode(x)), x, 1e-6) << "y = " << x;
  }
}

TEST(Srgb, MatchesThePiecewiseFormula) {
  const double breakpoint = 0.0031308;
  for (double x : {0.0, 0.001, breakpoint, breakpoint * (1 - 1e-6), breakpoint * (1 + 1e-6), 0.01,
                   0.18, 0.5, 1.0}) {
    EXPECT_NEAR(srgb_encode(static_cast<float>(x)), reference_encode(x), 1e-7) << "x = " << x;
  }
  // Both pieces meet at the breakpoint (to the precision of the published constants).
  EXPECT_NEAR(12.92 * breakpoint, 1.055 * std::pow(breakpoint, 1 / 2.4) - 0.055, 1e-7);
  EXPECT_NEAR(srgb_encode(static_cast<float>(breakpoint)), 0.0404499, 1e-6);
  EXPECT_NEAR(srgb_decode(0.04045f), 0.04045 / 12.92, 1e-9);
  EXPECT_FLOAT_EQ(srgb_encode(0.0f), 0.0f);
  EXPECT_NEAR(srgb_encode(1.0f), 1.0f, 1e-7);
  EXPECT_NEAR(srgb_decode(1.0f), 1.0f, 1e-7);
}

// ---- formats --------------------------------------------------------------------------------

TEST(ImageFormat, FromExtension) {
  EXPECT_EQ(image_format_for("a/b.png"), ImageFormat::png);
  EXPECT_EQ(image_format_for("b.PNG"), ImageFormat::png);
  EXPECT_EQ(image_format_for("b.jpg"), ImageFormat::jpeg);
  EXPECT_EQ(image_format_for("b.JPEG"), ImageFormat::jpeg);
  EXPECT_EQ(image_format_for("b.exr"), ImageFormat::exr);
  for (const char* bad : {"b.tif", "b", "png", "dir.png/b"}) {
    try {
      image_format_for(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::input);
      EXPECT_EQ(e.loc().file, bad);
      EXPECT_NE(e.message().find("expected .png, .jpg, .jpeg or .exr"), std::string::npos)
          << e.message();
    }
  }
}

// ---- PNG ------------------------------------------------------------------------------------

TEST(WriteImage, PngRoundTripIsSrgbEncodedAndClamped) {
  TempDir dir;
  const std::vector<float> values = {0.0f, 1.0f, 0.5f, 2.0f, kNaN, -0.25f, 0.002f, 0.18f};
  Film film(static_cast<int>(values.size()), 2);
  for (int x = 0; x < film.width(); ++x) {
    const float v = values[x];
    film.rgba(x, 0) = {v, v, v, 1.0f};
    film.rgba(x, 1) = {v, 0.0f, 1.0f, 0.25f};  // alpha is not written: PNG is opaque RGB
  }
  const std::string path = dir.file("out.png");
  write_image(path, film);

  const LoadedImage stored = read_image_values(path);
  ASSERT_EQ(stored.width, film.width());
  ASSERT_EQ(stored.height, 2);
  ASSERT_EQ(stored.channels, 3);
  for (int x = 0; x < film.width(); ++x) {
    const float v = values[x];
    const double clamped = std::isnan(v) ? 0.0 : std::clamp(static_cast<double>(v), 0.0, 1.0);
    const double expected = reference_encode(clamped);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(stored.at(x, 0, c), expected, 1.0 / 255) << x;
    // Row 1: colour is stored as given, never divided by the film's alpha.
    EXPECT_NEAR(stored.at(x, 1, 0), expected, 1.0 / 255) << x;
    EXPECT_FLOAT_EQ(stored.at(x, 1, 1), 0.0f);
    EXPECT_FLOAT_EQ(stored.at(x, 1, 2), 1.0f);
  }
  // The exact codes for the clamped ends and the mid value.
  EXPECT_FLOAT_EQ(stored.at(0, 0, 0), 0.0f);
  EXPECT_FLOAT_EQ(stored.at(1, 0, 0), 1.0f);
  EXPECT_FLOAT_EQ(stored.at(3, 0, 0), 1.0f);             // 2.0 clamped
  EXPECT_FLOAT_EQ(stored.at(4, 0, 0), 0.0f);             // NaN
  EXPECT_FLOAT_EQ(stored.at(5, 0, 0), 0.0f);             // negative
  EXPECT_FLOAT_EQ(stored.at(2, 0, 0), 188.0f / 255.0f);  // 0.5 → 0.73536 → code 188

  // read_image decodes the colour channels back to linear.
  const LoadedImage linear = read_image(path);
  ASSERT_EQ(linear.pixels.size(), stored.pixels.size());
  for (int x = 0; x < film.width(); ++x) {
    for (int y = 0; y < 2; ++y) {
      for (int c = 0; c < 3; ++c) {
        EXPECT_FLOAT_EQ(linear.at(x, y, c), srgb_decode(stored.at(x, y, c)));
      }
    }
  }
  EXPECT_NEAR(linear.at(2, 0, 0), 0.5, 0.005);
}

/// A PNG big enough to be deflated in many bands of rows at once (image/png_writer), with rows
/// no two alike (a band primed with the wrong rows, a band dropped or two swapped would show),
/// read back by OpenImageIO's own PNG reader: every byte as written, and the chunks valid
/// (OpenImageIO's libpng checks every CRC and the Adler-32 of the stream).
TEST(WriteImage, PngInManyBandsReadsBackExactly) {
  TempDir dir;
  const int w = 613, h = 1031;  // bands of ~72 rows: 14 of them, the last one shorter
  Film film(w, h);
  auto code = [](int x, int y, int c) { return (x * 7 + y * 13 + c * 101 + (x * y) % 17) % 256; };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      // Exact 8-bit codes: the linear value whose sRGB encoding is the code.
      auto v = [&](int c) { return srgb_decode(static_cast<float>(code(x, y, c)) / 255.0f); };
      // Half the rows flat, as a render's background is: long matches across band edges.
      film.rgba(x, y) = y % 200 < 100 ? std::array<float, 4>{v(0), v(1), v(2), 1.0f}
                                      : std::array<float, 4>{0.25f, 0.5f, 0.75f, 1.0f};
    }
  const std::string path = dir.file("big.png");
  write_image(path, film);
  const LoadedImage stored = read_image_values(path);
  ASSERT_EQ(stored.width, w);
  ASSERT_EQ(stored.height, h);
  ASSERT_EQ(stored.channels, 3);
  int wrong = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        const double want = y % 200 < 100 ? code(x, y, c) / 255.0
                                          : std::round(255 * reference_encode(0.25 * (c + 1))) / 255;
        if (std::abs(stored.at(x, y, c) - want) > 1e-6) ++wrong;
      }
  EXPECT_EQ(wrong, 0);
  // And compressed: the flat rows cost next to nothing (3·w·h = 1.9 MB raw).
  EXPECT_LT(fs::file_size(path), 1'400'000u);
}

TEST(WriteImage, JpegIsRgbSrgbEncoded) {
  TempDir dir;
  Film film(16, 16);
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 16; ++x) film.rgba(x, y) = {0.5f, 0.18f, 1.0f, 0.0f};
  }
  const std::string path = dir.file("out.jpg");
  write_image(path, film);
  const LoadedImage stored = read_image_values(path);
  ASSERT_EQ(stored.channels, 3);
  ASSERT_EQ(stored.width, 16);
  // Quality 95 on a flat colour is within a code or two of the encoded value.
  EXPECT_NEAR(stored.at(7, 7, 0), reference_encode(0.5), 2.0 / 255);
  EXPECT_NEAR(stored.at(7, 7, 1), reference_encode(0.18), 2.0 / 255);
  EXPECT_NEAR(stored.at(7, 7, 2), 1.0, 2.0 / 255);
  EXPECT_NEAR(read_image(path).at(7, 7, 0), 0.5, 0.01);
}

// ---- EXR ------------------------------------------------------------------------------------

TEST(WriteImage, ExrRoundTripKeepsEveryChannelExactly) {
  TempDir dir;
  Film film(5, 3);
  auto value = [](int x, int y, int c) {
    return static_cast<float>(x) * 1.25f + static_cast<float>(y) * 0.1f +
           static_cast<float>(c) / 7.0f - 0.3f;
  };
  for (int y = 0; y < film.height(); ++y) {
    for (int x = 0; x < film.width(); ++x) {
      if ((x + y) % 3 == 0) continue;  // a miss: the film's defaults
      film.rgba(x, y) = {value(x, y, 0), value(x, y, 1), 1e-30f, value(x, y, 3)};
      film.depth(x, y) = 3.14159265f * static_cast<float>(x + 1) + 1e-3f * static_cast<float>(y);
      film.normal(x, y) = {value(x, y, 5), -value(x, y, 6), 0.5f};
    }
  }
  film.rgba(1, 0)[0] = 7.5f;  // HDR values survive
  const std::string path = dir.file("out.exr");
  write_image(path, film);

  const LoadedImage image = read_image(path);
  ASSERT_EQ(image.width, 5);
  ASSERT_EQ(image.height, 3);
  ASSERT_EQ(image.channels, 8);
  const char* names[] = {"R", "G", "B", "A", "Z", "N.x", "N.y", "N.z"};
  int index[8];
  for (int k = 0; k < 8; ++k) {
    index[k] = image.channel_index(names[k]);
    ASSERT_GE(index[k], 0) << "no channel " << names[k];
  }
  for (int y = 0; y < film.height(); ++y) {
    for (int x = 0; x < film.width(); ++x) {
      const auto& c = film.rgba(x, y);
      const auto& n = film.normal(x, y);
      const float expected[8] = {c[0], c[1], c[2], c[3], film.depth(x, y), n[0], n[1], n[2]};
      for (int k = 0; k < 8; ++k) {
        EXPECT_EQ(image.at(x, y, index[k]), expected[k]) << names[k] << " at " << x << "," << y;
      }
      if ((x + y) % 3 == 0) {
        EXPECT_EQ(image.at(x, y, index[4]), kInf) << "a miss has Z = +inf";
      }
    }
  }

  // The file itself declares its depth and alpha channels and uses zip compression.
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().format, OIIO::TypeDesc::FLOAT);
  EXPECT_EQ(in->spec().channelnames[static_cast<size_t>(in->spec().z_channel)], "Z");
  EXPECT_EQ(in->spec().channelnames[static_cast<size_t>(in->spec().alpha_channel)], "A");
  EXPECT_EQ(in->spec().get_string_attribute("compression"), "zip");
}

// ---- check_writable and atomic replacement --------------------------------------------------

TEST(CheckWritable, MissingDirectoryIsAnInputError) {
  TempDir dir;
  const std::string missing = dir.file("nowhere");
  const std::string path = missing + "/x.png";
  try {
    check_writable(path);
    FAIL() << "accepted a path in a missing directory";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::input);
    EXPECT_EQ(e.loc().file, path);
    EXPECT_EQ(e.message(),
              "cannot write '" + path + "': directory '" + missing + "' does not exist");
  }
  EXPECT_THROW(write_image(path, Film(2, 2)), Error);
  EXPECT_FALSE(fs::exists(missing));
}

TEST(CheckWritable, AcceptsAndRejects) {
  TempDir dir;
  EXPECT_NO_THROW(check_writable(dir.file("ok.exr")));
  EXPECT_TRUE(dir.entries().empty()) << "check_writable must not create anything";
  if (::access(".", W_OK) == 0) {
    EXPECT_NO_THROW(check_writable("relative_to_cwd.png"));  // empty parent: the cwd
  }

  put(dir.file("plain"), "not a directory");
  try {
    check_writable(dir.file("plain") + "/x.png");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::input);
    EXPECT_NE(e.message().find("is not a directory"), std::string::npos) << e.message();
  }

  fs::create_directory(dir.file("taken.png"));
  try {
    check_writable(dir.file("taken.png"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::input);
    EXPECT_NE(e.message().find("is a directory"), std::string::npos) << e.message();
  }
}

TEST(WriteImage, UnknownExtensionFailsBeforeTouchingTheTarget) {
  TempDir dir;
  const std::string path = dir.file("keep.tif");
  put(path, "old contents");
  try {
    write_image(path, Film(4, 4));
    FAIL() << "wrote a .tif";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::input);
  }
  EXPECT_EQ(slurp(path), "old contents");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"keep.tif"});
}

TEST(WriteImage, FailureLeavesTheOldFileAndNoTemporaries) {
  TempDir dir;
  const std::string path = dir.file("keep.png");
  put(path, "old contents");
  try {
    write_image(path, Film());  // an empty film cannot be written
    FAIL() << "wrote an empty film";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::runtime);
  }
  EXPECT_EQ(slurp(path), "old contents");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"keep.png"});
}

TEST(WriteImage, ReplacesAnExistingFileWholeAndLeavesNoTemporaries) {
  TempDir dir;
  for (const char* name : {"a.png", "b.jpg", "c.exr"}) {
    const std::string path = dir.file(name);
    put(path, "old contents, not an image");
    Film big(8, 6);
    big.rgba(3, 2) = {1.0f, 0.0f, 0.0f, 1.0f};
    write_image(path, big);
    EXPECT_EQ(read_image(path).width, 8) << name;

    Film small(3, 2);  // flat, so that JPEG's chroma subsampling keeps the colour
    for (int y = 0; y < 2; ++y) {
      for (int x = 0; x < 3; ++x) small.rgba(x, y) = {0.0f, 1.0f, 0.0f, 1.0f};
    }
    write_image(path, small);
    const LoadedImage back = read_image(path);
    EXPECT_EQ(back.width, 3) << name;
    EXPECT_EQ(back.height, 2) << name;
    EXPECT_NEAR(back.at(1, 1, 1), 1.0, 0.05) << name;
  }
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"a.png", "b.jpg", "c.exr"}));
}

TEST(ReadImage, MissingFileIsAnInputError) {
  TempDir dir;
  const std::string path = dir.file("absent.png");
  try {
    read_image(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::input);
    EXPECT_EQ(e.loc().file, path);
    EXPECT_NE(e.message().find("does not exist"), std::string::npos) << e.message();
  }
  put(dir.file("garbage.png"), "this is not a PNG");
  try {
    read_image(dir.file("garbage.png"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::runtime);
    EXPECT_NE(e.message().find("cannot read"), std::string::npos) << e.message();
  }
}

}  // namespace
}  // namespace zs
