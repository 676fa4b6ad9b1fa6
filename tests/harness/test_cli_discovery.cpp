/// @file test_cli_discovery.cpp
/// What a newcomer finds: `motomu --version` (version and commit), `motomu estimators` (every
/// shipped config with its description, sorted), `estimate --help` naming them in that order,
/// `-o` wherever `--out` exists, units in the log help; the configs' `description:` key read
/// strictly (a string, nothing else).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "motomu/core/error.hpp"
#include "motomu/estimators/registry.hpp"
#include "motomu/harness/replay.hpp"

namespace motomu {
namespace {

namespace fs = std::filesystem;
using test_support::CliResult;
using test_support::runCli;

/// The shipped config files' names, as the directory holds them.
std::vector<std::string> shippedFiles() {
  std::vector<std::string> names;
  for (const auto& e :
       fs::directory_iterator(std::string(MOTOMU_DATA_DIR) + "/benchmarks/estimators")) {
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

TEST(CliDiscovery, VersionNamesVersionAndCommit) {
  for (const char* flag : {"--version", "-V"}) {
    const CliResult r = runCli(flag);
    ASSERT_EQ(r.exit_code, 0) << r.all();
    EXPECT_EQ(r.out.rfind("motomu 0.", 0), 0u) << r.out;
    const auto commit = r.out.find("(commit ");
    ASSERT_NE(commit, std::string::npos) << r.out;
    // A hash (or "unknown" outside a checkout), never empty.
    EXPECT_GT(r.out.find(')', commit), commit + 8) << r.out;
  }
}

TEST(CliDiscovery, EveryShippedConfigHasADescriptionAndIsListedInOrder) {
  const std::vector<std::string> files = shippedFiles();
  ASSERT_GE(files.size(), 10u);
  EXPECT_EQ(shippedEstimatorNames(), files);
  const std::vector<ShippedEstimator> shipped = shippedEstimators();
  ASSERT_EQ(shipped.size(), files.size());
  for (const ShippedEstimator& e : shipped) {
    EXPECT_FALSE(e.description.empty()) << e.path << " has no description:";
    EXPECT_EQ(e.description.find('\n'), std::string::npos) << e.path;
    EXPECT_LE(e.description.size(), 160u) << e.path << ": one line";
  }
  const CliResult r = runCli("estimators");
  ASSERT_EQ(r.exit_code, 0) << r.all();
  std::size_t at = 0;
  for (const ShippedEstimator& e : shipped) {
    const auto line = r.out.find("\n" + e.name + " ", at);
    ASSERT_NE(line, std::string::npos) << e.name << " missing or out of order:\n" << r.out;
    const auto end = r.out.find('\n', line + 1);
    const std::string text = r.out.substr(line + 1, end - line - 1);
    EXPECT_NE(text.find(e.description), std::string::npos) << text;
    EXPECT_NE(text.find(e.type), std::string::npos) << text;
    EXPECT_EQ(text.find("[default]") != std::string::npos, e.name == kDefaultEstimator) << text;
    at = end;
  }
}

TEST(CliDiscovery, EstimateHelpNamesTheShippedEstimatorsInOrderAndTheUnits) {
  const CliResult r = runCli("estimate --help");
  ASSERT_EQ(r.exit_code, 0) << r.all();
  std::string names;
  for (const std::string& n : shippedFiles()) names += (names.empty() ? "" : ", ") + n;
  // CLI11 may wrap the help text: compare with the whitespace collapsed.
  std::string help;
  for (char c : r.out) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      if (!help.empty() && help.back() != ' ') help += ' ';
    } else {
      help += c;
    }
  }
  EXPECT_NE(help.find(names), std::string::npos) << names << "\n" << r.out;
  for (const char* unit : {"t [s]", "[N m", "ax [m/s^2]", "[rad/s]"}) {
    EXPECT_NE(help.find(unit), std::string::npos) << unit << "\n" << r.out;
  }
}

TEST(CliDiscovery, EveryOutOptionHasTheShortO) {
  const char* const commands[] = {"tyre",
                                  "fit",
                                  "simulate",
                                  "import",
                                  "estimate",
                                  "compare",
                                  "run",
                                  "merge",
                                  "tune",
                                  "submit",
                                  "wetness simulate",
                                  "wetness psd",
                                  "wetness classify",
                                  "wetness train",
                                  "wetness evaluate"};
  int with_out = 0;
  for (const char* c : commands) {
    const CliResult r = runCli(std::string(c) + " --help");
    ASSERT_EQ(r.exit_code, 0) << c << ": " << r.all();
    if (r.out.find("--out") == std::string::npos) continue;
    ++with_out;
    EXPECT_NE(r.out.find("-o,--out"), std::string::npos) << c << ":\n" << r.out;
  }
  EXPECT_GE(with_out, 13);
}

TEST(CliDiscovery, TheDescriptionKeyIsAStringOrAnError) {
  const fs::path dir = test_support::testDir();
  const std::string good = (dir / "good.yaml").string(), bad = (dir / "bad.yaml").string();
  std::ofstream(good) << "type: ekf\nname: mine\ndescription: \"my EKF\"\n";
  std::ofstream(bad) << "type: ekf\nname: mine\ndescription: {text: my EKF}\n";
  EXPECT_NO_THROW(harness::loadEstimator(good));
  try {
    harness::loadEstimator(bad);
    FAIL() << "a mapping as description accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "description");
    EXPECT_EQ(e.line(), 3);
  }
  // Every shipped config builds with its description (the reader accepts the key).
  for (const ShippedEstimator& e : shippedEstimators()) {
    EXPECT_NO_THROW(harness::loadEstimator(e.path)) << e.path;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace motomu
