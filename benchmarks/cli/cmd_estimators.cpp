/// @file cmd_estimators.cpp
/// `motomu estimators`: every shipped estimator config (benchmarks/estimators/*.yaml) by name,
/// sorted, with its type and its one-line `description:`; the default one marked.
/// Exit codes: 0 ok, 2 a shipped config that cannot be read (file, line and key named).
#include <algorithm>
#include <iostream>
#include <string>

#include "command.hpp"
#include "motomu/estimators/registry.hpp"

namespace motomu::cli {
namespace {

int run() {
  const std::vector<ShippedEstimator> shipped = shippedEstimators();
  std::size_t name_width = 4, type_width = 4;
  for (const ShippedEstimator& e : shipped) {
    name_width = std::max(name_width, e.name.size());
    type_width = std::max(type_width, e.type.size());
  }
  const auto pad = [](const std::string& s, std::size_t width) {
    return s + std::string(width - s.size() + 2, ' ');
  };
  std::cout << pad("name", name_width) << pad("type", type_width) << "description\n";
  for (const ShippedEstimator& e : shipped) {
    std::cout << pad(e.name, name_width) << pad(e.type, type_width) << e.description
              << (e.name == kDefaultEstimator ? " [default]" : "") << "\n";
  }
  std::cout << "(" << shipped.size() << " configs in " << dataPath("benchmarks/estimators")
            << "; use one with --estimator NAME)\n";
  return 0;
}

const CommandRegistrar kRegistrar(31, [](CLI::App& app) -> std::function<int()> {
  app.add_subcommand("estimators",
                     "List the shipped estimator configs with their type and description");
  return [] { return run(); };
});

}  // namespace
}  // namespace motomu::cli
