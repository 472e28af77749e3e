// The zeroset executable without OpenImageIO linked in (image/image_backend.h): commands that
// need no OpenImageIO (info, povray, strategies, a render to PNG) never load the module
// zeroset-oiio.so, and one that does (a render to EXR) fails cleanly, with exit code 2 and the
// file and the loader's reason, when the module cannot be loaded.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../support/run_command.h"

#include "image/image_io.h"

namespace zs {
namespace {

namespace fs = std::filesystem;

test::CommandResult run(const std::string& environment, const std::string& arguments) {
  return test::run_shell(environment + " " + ZS_BINARY + " " + arguments + " 2>&1");
}

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("zeroset_module_" + name + "_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir;
}

const std::string missing = "ZEROSET_IMAGE_MODULE=/nonexistent/dir/zeroset-oiio.so";

TEST(ImageModule, ExecutableDoesNotLinkOpenImageIO) {
  const test::CommandResult r = test::run_shell(std::string("readelf -d ") + ZS_BINARY);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("(NEEDED)"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("OpenImageIO"), std::string::npos) << r.output;
}

TEST(ImageModule, ModuleIsBesideTheExecutable) {
  EXPECT_TRUE(fs::exists(fs::path(ZS_BINARY).parent_path() / "zeroset-oiio.so"));
}

TEST(ImageModule, CommandsWithoutImagesRunWithoutTheModule) {
  const std::string scene = std::string(ZS_TEST_DIR) + "/scenes/tiny.toml";
  const test::CommandResult info = run(missing, "info " + scene);
  EXPECT_EQ(info.exit_code, 0) << info.output;
  const test::CommandResult strategies = run(missing, "strategies");
  EXPECT_EQ(strategies.exit_code, 0) << strategies.output;
  const fs::path dir = scratch("povray");
  const test::CommandResult povray =
      run(missing, "povray " + scene + " -o " + (dir / "tiny.pov").string());
  EXPECT_EQ(povray.exit_code, 0) << povray.output;
  EXPECT_TRUE(fs::exists(dir / "tiny.pov"));
  fs::remove_all(dir);
}

TEST(ImageModule, MissingModuleIsAnInputErrorNamingTheFile) {
  const fs::path dir = scratch("missing");
  const fs::path out = dir / "never.exr";
  const std::string scene = std::string(ZS_TEST_DIR) + "/scenes/tiny.toml";
  const test::CommandResult r = run(missing, "render " + scene + " --no-progress -o " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/dir/zeroset-oiio.so"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cannot open shared object file"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

TEST(ImageModule, ModuleThatIsNotASharedObjectIsAnInputError) {
  const fs::path dir = scratch("bogus");
  const fs::path bogus = dir / "zeroset-oiio.so";
  std::ofstream(bogus) << "not an ELF file\n";
  const fs::path out = dir / "never.exr";
  const std::string scene = std::string(ZS_TEST_DIR) + "/scenes/tiny.toml";
  const test::CommandResult r = run("ZEROSET_IMAGE_MODULE=" + bogus.string(),
                                    "render " + scene + " --no-progress -o " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(bogus.string()), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

// The same scene to PNG without the module (libpng in the executable) and to EXR through it:
// the two files hold the same colours (8-bit sRGB against linear float, within a code value).
TEST(ImageModule, PngNeedsNoModuleAndMatchesTheExrThroughIt) {
  const fs::path dir = scratch("render");
  const fs::path png = dir / "tiny.png", exr = dir / "tiny.exr";
  const std::string scene = std::string(ZS_TEST_DIR) + "/scenes/tiny.toml";
  const test::CommandResult a = run(missing, "render " + scene + " --no-progress -o " + png.string());
  EXPECT_EQ(a.exit_code, 0) << a.output;
  const test::CommandResult b = run("", "render " + scene + " --no-progress -o " + exr.string());
  EXPECT_EQ(b.exit_code, 0) << b.output;
  const LoadedImage p = read_image(png.string());  // decoded to linear
  const LoadedImage e = read_image(exr.string());
  ASSERT_EQ(p.width, 64);
  ASSERT_EQ(p.height, 48);
  ASSERT_EQ(e.width, 64);
  ASSERT_EQ(e.height, 48);
  ASSERT_EQ(p.channels, 3);
  double worst = 0;
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const float linear = std::clamp(e.at(x, y, c), 0.0f, 1.0f);
        const double code = std::abs(srgb_encode(p.at(x, y, c)) - srgb_encode(linear)) * 255.0;
        worst = std::max(worst, code);
      }
  EXPECT_LE(worst, 0.5 + 1e-3);  // rounding to the nearest 8-bit code, nothing more
  fs::remove_all(dir);
}

}  // namespace
}  // namespace zs
