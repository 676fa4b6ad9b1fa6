/// @file main.cpp
/// The `motomu` command line: one subcommand per cmd_*.cpp; `motomu --version` prints the
/// version and the git commit the build was configured at.

#include <algorithm>
#include <exception>
#include <iostream>
#include <map>
#include <string>

#include "command.hpp"
#include "motomu/core/error.hpp"

namespace motomu::cli {

std::vector<RegisteredCommand>& registeredCommands() {
  static std::vector<RegisteredCommand> commands;
  return commands;
}

CommandRegistrar::CommandRegistrar(int order, CommandSetup setup) {
  registeredCommands().push_back({order, std::move(setup)});
}

}  // namespace motomu::cli

int main(int argc, char** argv) {
  using namespace motomu::cli;
  CLI::App app{"motomu: friction-potential estimation for motorcycles"};
  // Configure-time facts (benchmarks/CMakeLists.txt): the project version and the commit.
  app.set_version_flag("--version,-V", std::string("motomu ") + MOTOMU_VERSION + " (commit " +
                                           MOTOMU_GIT_COMMIT + ")");
  app.require_subcommand(1);
  auto commands = registeredCommands();
  std::sort(commands.begin(), commands.end(),
            [](const auto& a, const auto& b) { return a.order < b.order; });
  std::map<CLI::App*, std::function<int()>> runners;
  for (auto& c : commands) {
    const size_t before = app.get_subcommands({}).size();
    auto run = c.setup(app);
    auto subs = app.get_subcommands({});
    if (subs.size() > before) runners[subs.back()] = run;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help / --version print and exit 0; a usage error is bad input: its message, status 2.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    for (auto& [sub, run] : runners) {
      if (sub->parsed()) return run();
    }
  } catch (const motomu::InputError& e) {
    std::cerr << "motomu: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "motomu: error: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
