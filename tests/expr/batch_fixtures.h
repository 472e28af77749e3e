// What the batched-evaluator suites (batch_eval_test, batch_gradient_test) share: lane inputs
// that exercise the edges, and the catalogue's equations (surfaces/*.toml: `equation = "…"`,
// `[params]` `name = { default = v …`), read line by line (no TOML parser in the expr tests).
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "expr/expr.h"

namespace zs::expr {

/// Inputs that exercise the edges: a quarter special values, the rest over many magnitudes and
/// both signs, and values near the branch points of the ops (0, ±1, integers).
template <class T>
std::vector<T> lane_inputs(size_t count, uint64_t seed) {
  const T inf = std::numeric_limits<T>::infinity();
  const T special[] = {T(0),
                       -T(0),
                       T(1),
                       T(-1),
                       T(2),
                       T(0.5),
                       inf,
                       -inf,
                       std::numeric_limits<T>::quiet_NaN(),
                       -std::numeric_limits<T>::quiet_NaN(),
                       std::numeric_limits<T>::denorm_min(),
                       -std::numeric_limits<T>::min() / 4,
                       std::numeric_limits<T>::max(),
                       std::numeric_limits<T>::lowest()};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1), exponent(-12, 12), near(-3, 3);
  std::vector<T> v(count);
  for (T& x : v) {
    const double u = unit(rng);
    if (u < 0.25)
      x = special[rng() % std::size(special)];
    else if (u < 0.5)
      x = static_cast<T>(near(rng));
    else
      x = static_cast<T>((unit(rng) < 0.5 ? -1 : 1) * std::pow(10.0, exponent(rng)));
  }
  return v;
}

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
