// The zeroset executable without OpenImageIO linked in (image/image_backend.h): commands that
// need no image never load the module zeroset-oiio.so, and one that does fails cleanly, with
// exit code 2 and the file and the loader's reason, when the module cannot be loaded.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../support/run_command.h"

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
  const fs::path out = dir / "never.png";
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
  const fs::path out = dir / "never.png";
  const std::string scene = std::string(ZS_TEST_DIR) + "/scenes/tiny.toml";
  const test::CommandResult r = run("ZEROSET_IMAGE_MODULE=" + bogus.string(),
                                    "render " + scene + " --no-progress -o " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(bogus.string()), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

TEST(ImageModule, RenderLoadsTheModuleAndWritesTheImage) {
  const fs::path dir = scratch("render");
  const fs::path out = dir / "tiny.png";
  const std::string scene = std::string(ZS_TEST_DIR) + "/scenes/tiny.toml";
  const test::CommandResult r = run("", "render " + scene + " --no-progress -o " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out));
  EXPECT_GT(fs::file_size(out), 0u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace zs
