/// @file cli_runner.cpp
#include "cli_runner.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>

namespace motomu::test_support {

std::string cliPath() { return MOTOMU_CLI; }

CliResult runCli(const std::string& args, const std::string& prefix) {
  const std::filesystem::path d = testDir();
  const std::string out = (d / "cli_stdout.txt").string(), err = (d / "cli_stderr.txt").string();
  const std::string cmd =
      prefix + "'" + cliPath() + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, readTextFile(out), readTextFile(err)};
}

}  // namespace motomu::test_support
