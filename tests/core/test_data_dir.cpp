/// The shipped-data lookup (core/data_dir.hpp): the environment variable first, then the data
/// of the installed package a program registers (setPackageDataDir), then the binary-relative
/// places; a registered directory without the data is passed over.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "motomu/core/data_dir.hpp"
#include "motomu/core/package_data_dir.hpp"
#include "temp_files.hpp"

namespace motomu {
namespace {

namespace fs = std::filesystem;

/// Unsets MOTOMU_DATA_DIR and the registered package directory for one test; restores both.
class DataDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const char* env = std::getenv("MOTOMU_DATA_DIR")) saved_env_ = env;
    unsetenv("MOTOMU_DATA_DIR");
    setPackageDataDir("");
  }
  void TearDown() override {
    setPackageDataDir("");
    if (saved_env_) {
      setenv("MOTOMU_DATA_DIR", saved_env_->c_str(), 1);
    } else {
      unsetenv("MOTOMU_DATA_DIR");
    }
  }
  /// A directory that holds what dataDir() looks for (benchmarks/estimators/).
  static std::string dataTree(const std::string& name) {
    const fs::path root = test_support::tempDir(name);
    fs::create_directories(root / "benchmarks" / "estimators");
    return fs::canonical(root).string();
  }
  std::optional<std::string> saved_env_;
};

TEST_F(DataDirTest, RegisteredPackageDataIsFoundBeforeTheBinaryRelativePlaces) {
  // The test binary sits in the build tree: without registration, build/share/motomu (the
  // source tree) is found.
  const std::string build_tree = dataDir();
  const std::string package = dataTree("prefix/share/motomu");
  ASSERT_NE(build_tree, package);
  setPackageDataDir(package);
  EXPECT_EQ(dataDir(), package);
  EXPECT_EQ(dataPath("data/bikes/x.yaml"), (fs::path(package) / "data/bikes/x.yaml").string());
  const std::vector<std::string> candidates = dataDirCandidates();
  ASSERT_GE(candidates.size(), 2u);
  EXPECT_EQ(candidates.front(), package);
  setPackageDataDir("");
  EXPECT_EQ(dataDir(), build_tree);
}

TEST_F(DataDirTest, RegisteredDirectoryWithoutTheDataIsPassedOver) {
  const std::string build_tree = dataDir();
  setPackageDataDir(test_support::tempDir("moved_prefix/share/motomu").string());
  EXPECT_EQ(dataDir(), build_tree);
}

TEST_F(DataDirTest, EnvironmentVariableWinsOverTheRegisteredPackage) {
  setPackageDataDir(dataTree("prefix/share/motomu"));
  const std::string env = dataTree("override");
  setenv("MOTOMU_DATA_DIR", env.c_str(), 1);
  EXPECT_EQ(dataDir(), env);
  EXPECT_EQ(dataDirCandidates().front(), env);
}

}  // namespace
}  // namespace motomu
