/// @file main.cpp
/// The `motomu` command line: subcommands tyre, simulate, estimate, run, merge.

#include <algorithm>
#include <exception>
#include <iostream>
#include <map>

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
