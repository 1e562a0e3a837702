#pragma once
// Runs the `pkm` tool from a test as a user would (through the shell, output
// to files) and collects exit code, stdout and stderr. Shared by the CLI tests.
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace pkm::test {

struct RunResult {
  int exit_code{-1};
  std::string out, err;
  double seconds{0};  ///< wall time of the run
};

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Single-quoted for /bin/sh.
inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Runs `prefix binary args...` to completion, stdout and stderr into
/// `dir`/stdout.txt and `dir`/stderr.txt. `prefix`: e.g. an environment
/// change or "timeout 60 ".
inline RunResult run_binary(const std::string& binary, const std::vector<std::string>& args,
                            const std::filesystem::path& dir, const std::string& prefix = "") {
  std::string command = prefix + shell_quote(binary);
  for (const std::string& a : args) {
    command += ' ';  // (not " " + ...: a GCC 12 -Wrestrict false positive)
    command += shell_quote(a);
  }
  command += " >" + shell_quote((dir / "stdout.txt").string()) + " 2>" + shell_quote((dir / "stderr.txt").string());
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(command.c_str());
  RunResult r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(dir / "stdout.txt");
  r.err = slurp(dir / "stderr.txt");
  return r;
}

}  // namespace pkm::test
