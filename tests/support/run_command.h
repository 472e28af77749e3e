// Runs a shell command for the tests that drive the real zeroset binary (tests/app, ZS_BINARY)
// and collects what it printed and how it exited. One copy for every such suite.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace zs::test {

struct CommandResult {
  int exit_code = -1;  ///< the process's exit code; -1 when it died by a signal
  std::string output;  ///< stdout, and stderr when the command redirects it there
};

inline CommandResult run_shell(const std::string& command) {
  CommandResult r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace zs::test
