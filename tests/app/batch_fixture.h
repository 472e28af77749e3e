// The fixture the tests of `zeroset batch` share (batch_test.cpp, batch_signals_test.cpp): a
// fresh directory per test with copies of committed scenes and references, the binary run through
// the shell, and results.json read back.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../support/run_command.h"

namespace zs::test {

namespace fs = std::filesystem;
using nlohmann::json;

inline CommandResult run(const std::string& arguments, bool with_stderr = true,
                  bool prefix_binary = true) {
  const std::string command = (prefix_binary ? std::string(ZS_BINARY) + " " : std::string()) +
                              arguments + (with_stderr ? " 2>&1" : prefix_binary ? " 2>/dev/null" : "");
  return test::run_shell(command);
}

inline std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline json results(const fs::path& out) { return json::parse(slurp(out / "results.json")); }

inline const json& scene(const json& results, const std::string& name) {
  for (const json& s : results.at("scenes"))
    if (s.at("name") == name) return s;
  throw std::runtime_error("no scene " + name);
}

const fs::path source_dir = ZS_SOURCE_DIR;
const fs::path scenes_dir = fs::path(ZS_TEST_DIR) / "scenes";
const fs::path references_dir = fs::path(ZS_TEST_DIR) / "references";

/// A fresh directory per test, removed afterwards.
class Batch : public testing::Test {
 protected:
  void SetUp() override {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (std::string("zeroset_batch_") + info->name() + "_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  /// A scene directory holding copies of the named committed scenes.
  fs::path scenes(const std::vector<std::string>& names, const std::string& sub = "scenes") {
    const fs::path d = dir_ / sub;
    fs::create_directories(d);
    for (const auto& n : names) fs::copy_file(scenes_dir / (n + ".toml"), d / (n + ".toml"));
    return d;
  }
  /// A references directory holding copies of the named committed references.
  fs::path references(const std::vector<std::string>& names) {
    const fs::path d = dir_ / "references";
    fs::create_directories(d);
    for (const auto& n : names) fs::copy_file(references_dir / (n + ".png"), d / (n + ".png"));
    return d;
  }
  fs::path dir_;
};

}  // namespace zs::test
