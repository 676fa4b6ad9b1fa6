#pragma once
/// @file cli_runner.hpp
/// Runs the `motomu` binary (MOTOMU_CLI, set by tests/CMakeLists.txt) for end-to-end tests:
/// exit code, stdout and stderr captured separately (motomu_test_support).
#include <string>

#include "temp_files.hpp"

namespace motomu::test_support {

struct CliResult {
  int exit_code = -1;                            ///< -1 when the process did not exit normally
  std::string out;                               ///< stdout
  std::string err;                               ///< stderr
  std::string all() const { return out + err; }  ///< stdout, then stderr
};

/// The path of the motomu CLI the tests run.
std::string cliPath();

/// `motomu ARGS` through the shell (ARGS is shell text: quote paths with spaces). `prefix` is
/// shell text run before it in the same shell (e.g. "ulimit -f 8; "). Its stdout and stderr
/// go through files in testDir().
CliResult runCli(const std::string& args, const std::string& prefix = "");

}  // namespace motomu::test_support
