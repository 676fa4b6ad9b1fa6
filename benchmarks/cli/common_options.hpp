#pragma once
/// @file common_options.hpp
/// Options and checks that several `motomu` subcommands share.

#include <CLI/CLI.hpp>
#include <string>

namespace motomu::cli {

/// The --bike / --front-tyre / --rear-tyre files that replace the bike and tyre files of an
/// estimator config's model (BuildContext::replace).
struct ModelFileArgs {
  std::string bike, front_tyre, rear_tyre;
};

/// Adds --bike, --front-tyre, --rear-tyre to `sub`; `who` names what models them in the help
/// ("the estimator", "every estimator").
void addModelFileOptions(CLI::App* sub, ModelFileArgs* args, const std::string& who);

/// @throws InputError naming the file and its option when a given file is not a readable
///   regular file.
void checkModelFiles(const ModelFileArgs& args);

/// The number of online CPUs (at least 1): the default of every --jobs.
int defaultJobs();

}  // namespace motomu::cli
