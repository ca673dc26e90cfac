#pragma once
// Runs the `sca` program (SCA_CLI, defined for the test targets that use it) through a shell.

#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace sca::test {

struct CliRun {
  int status = -1;
  std::string out;  // stdout and stderr together
};

/// `sca ARGS 2>&1`: its exit status (-1 when it did not exit normally) and its output.
inline CliRun runCli(const std::string& args) {
  CliRun r;
  const std::string cmd = std::string(SCA_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  while (const std::size_t n = fread(buf.data(), 1, buf.size(), pipe)) r.out.append(buf.data(), n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

}  // namespace sca::test
