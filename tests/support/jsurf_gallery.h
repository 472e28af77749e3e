// tests/support/jsurf_gallery: the 28 gallery files of IMAGINARY/jsurf's examples/
// (Apache-2.0), committed under tests/scene/jsurf_gallery (its README: where they come from, the
// licence), for the tests that read them all.
#pragma once

#include <algorithm>
#include <filesystem>
#include <vector>

namespace testing_support {

/// The gallery's .jsurf files, sorted by name (empty when the folder is missing).
inline std::vector<std::filesystem::path> jsurf_gallery_files() {
  const std::filesystem::path dir = std::filesystem::path(ZS_TEST_DIR) / "scene" / "jsurf_gallery";
  std::vector<std::filesystem::path> files;
  if (!std::filesystem::is_directory(dir)) return files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".jsurf") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace testing_support
