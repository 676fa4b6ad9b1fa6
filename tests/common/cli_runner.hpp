#pragma once
/// @file cli_runner.hpp
/// Runs the `motomu` binary (MOTOMU_CLI, set by tests/CMakeLists.txt) for end-to-end tests:
/// exit code, stdout and stderr captured separately, plus a per-process scratch directory.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace motomu::test_support {

struct CliResult {
  int exit_code = -1;                            ///< -1 when the process did not exit normally
  std::string out;                               ///< stdout
  std::string err;                               ///< stderr
  std::string all() const { return out + err; }  ///< stdout, then stderr
};

/// The whole content of a text file ("" if it cannot be read).
inline std::string readTextFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// temp/motomu_NAME_PID, created (not emptied).
inline std::filesystem::path scratchDir(const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() /
      ("motomu_" + name + "_" + std::to_string(static_cast<long>(::getpid())));
  std::filesystem::create_directories(d);
  return d;
}

/// `motomu ARGS` through the shell (ARGS is shell text: quote paths with spaces).
inline CliResult runCli(const std::string& args) {
  const std::filesystem::path d = scratchDir("cli_runner");
  const std::string out = (d / "out.txt").string(), err = (d / "err.txt").string();
  const std::string cmd =
      std::string("'") + MOTOMU_CLI + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, readTextFile(out), readTextFile(err)};
}

}  // namespace motomu::test_support
