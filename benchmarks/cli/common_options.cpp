/// @file common_options.cpp
#include "common_options.hpp"

#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "motomu/core/error.hpp"

namespace motomu::cli {

namespace {
void checkModelFile(const std::string& path, const char* option, const char* what) {
  if (path.empty()) return;
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) return;
  throw InputError(path, 0, option,
                   std::string("cannot read the ") + what + " file (" +
                       (std::filesystem::exists(path, ec) ? "not a regular file" : "no such file") +
                       ")");
}
}  // namespace

void addModelFileOptions(CLI::App* sub, ModelFileArgs* args, const std::string& who) {
  sub->add_option("--bike", args->bike,
                  "bike YAML " + who + " models (replaces the config's model.bike)");
  sub->add_option("--front-tyre", args->front_tyre,
                  "front tyre .tir " + who + " models (replaces the config's front_tyre)");
  sub->add_option("--rear-tyre", args->rear_tyre,
                  "rear tyre .tir " + who + " models (replaces the config's rear_tyre)");
}

void checkModelFiles(const ModelFileArgs& args) {
  checkModelFile(args.bike, "--bike", "bike");
  checkModelFile(args.front_tyre, "--front-tyre", "front tyre");
  checkModelFile(args.rear_tyre, "--rear-tyre", "rear tyre");
}

int defaultJobs() {
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<int>(n) : 1;
}

}  // namespace motomu::cli
