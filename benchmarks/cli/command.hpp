#pragma once
/// @file command.hpp
/// Subcommands of the `motomu` CLI register themselves (one file per command, cmd_*.cpp).

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace motomu::cli {

/// `setup` adds the subcommand to the app and returns the function that runs it (returns the
/// process exit code).
using CommandSetup = std::function<std::function<int()>(CLI::App& app)>;

struct CommandRegistrar {
  CommandRegistrar(int order, CommandSetup setup);
};

struct RegisteredCommand {
  int order;
  CommandSetup setup;
};
std::vector<RegisteredCommand>& registeredCommands();

}  // namespace motomu::cli
