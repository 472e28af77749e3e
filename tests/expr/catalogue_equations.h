// The catalogue's equations (surfaces/*.toml: `equation = "…"`, `[params]` `name = { default = v
// …`) for the expr tests that run every one of them, read line by line (no TOML parser in the
// expr module's tests).
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "expr/expr.h"

namespace zs::expr {

struct CatalogueEquation {
  std::string name, text;
  Params params;
};

inline std::vector<CatalogueEquation> catalogue_equations() {
  std::vector<CatalogueEquation> all;
  for (const auto& entry : std::filesystem::directory_iterator(ZS_SOURCE_DIR "/surfaces")) {
    if (entry.path().extension() != ".toml") continue;
    std::ifstream in(entry.path());
    CatalogueEquation e{entry.path().stem().string(), "", {}};
    bool in_params = false;
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("equation = \"", 0) == 0) e.text = line.substr(12, line.rfind('"') - 12);
      if (line.rfind('[', 0) == 0)
        in_params = line.find("param") != std::string::npos;
      else if (const size_t at = line.find("default = "); in_params && at != std::string::npos)
        e.params[line.substr(0, line.find(' '))] = std::stod(line.substr(at + 10));
    }
    if (!e.text.empty()) all.push_back(e);
  }
  return all;
}

}  // namespace zs::expr
