// `zeroset stress`: the command writes both files whole, with a cell for each strategy and
// precision asked for, and names an unknown case as bad input (exit code 2).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace zs {
namespace {

namespace fs = std::filesystem;

int run(const std::string& arguments) {
  const int status = std::system((std::string(ZS_BINARY) + " " + arguments + " 2>/dev/null").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(StressCommand, WritesTheTableAsMarkdownAndJson) {
  const fs::path dir = fs::temp_directory_path() / ("zeroset_stress_" + std::to_string(getpid()));
  fs::remove_all(dir);
  ASSERT_EQ(run("stress --case tangent-sphere,pole-1/x --strategies sturm,march-bisect --size 15 -o " + dir.string()), 0);
  const std::string md = slurp(dir / "stress.md"), json = slurp(dir / "stress.json");
  EXPECT_NE(md.find("| case | sturm | march-bisect |"), std::string::npos) << md;
  EXPECT_NE(md.find("## float"), std::string::npos);
  EXPECT_NE(md.find("## double"), std::string::npos);
  EXPECT_NE(md.find("| `tangent-sphere` |"), std::string::npos);
  // sturm cannot serve 1/x: the cell says so instead of a number.
  EXPECT_NE(json.find("\"strategy\": \"sturm\", \"precision\": \"double\", \"error\": \"object 'pole': strategy 'sturm' needs a polynomial"),
            std::string::npos)
      << json;
  EXPECT_NE(json.find("\"id\": \"pole-1/x\""), std::string::npos);
  fs::remove_all(dir);
}

TEST(StressCommand, UnknownCaseIsBadInput) {
  const fs::path dir = fs::temp_directory_path() / ("zeroset_stress_bad_" + std::to_string(getpid()));
  EXPECT_EQ(run("stress --case tangent-sphre -o " + dir.string()), 2);
  EXPECT_EQ(run("stress --strategies sturn -o " + dir.string()), 2);
  EXPECT_FALSE(fs::exists(dir / "stress.md"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace zs
