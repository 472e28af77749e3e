// app/stress_report: the files `zeroset stress` writes — stress.md (tables per precision, the
// tangent pixels apart, the warnings of undefined fields) and stress.json (every number).
#pragma once

#include <string>
#include <vector>

#include "app/stress_run.h"

namespace zs {

/// One row of the table: a case, its reference, and its cells.
struct StressRow {
  const StressCase* c = nullptr;
  StressReference reference;
  std::vector<StressCell> cells;
};

/// How the table was made.
struct StressSetup {
  std::string command;
  int size = 0;
  int threads = 0;
  double seconds = 0;  ///< the whole run
  std::vector<std::string> strategies;
  std::vector<std::string> precisions;
};

/// Writes DIR/stress.md and DIR/stress.json (each atomically).
void write_stress_report(const std::string& dir, const StressSetup& setup, const std::vector<StressRow>& rows);

}  // namespace zs
