/// @file test_test_support.cpp
/// The test-support library's temporary files (tests/common/temp_files.hpp): a directory per
/// test holding the process id and the test's name, removed when the test ends.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "temp_files.hpp"

namespace motomu::test_support {
namespace {

namespace fs = std::filesystem;

TEST(TestSupport, TheTestDirectoryHoldsTheProcessAndTheTestName) {
  const fs::path d = testDir();
  EXPECT_TRUE(fs::is_directory(d));
  const std::string name = d.filename().string();
  EXPECT_EQ(name, "motomu_" + std::to_string(static_cast<long>(::getpid())) +
                      "_TestSupport_TheTestDirectoryHoldsTheProcessAndTheTestName");
  EXPECT_EQ(tempPath("a/b.txt"), d / "a" / "b.txt");
  EXPECT_TRUE(fs::is_directory(d / "a"));
  const fs::path f = writeTempFile("c/d.yaml", "key: 1\n");
  EXPECT_EQ(f, d / "c" / "d.yaml");
  EXPECT_EQ(readTextFile(f), "key: 1\n");
  EXPECT_EQ(readTextFile(d / "missing"), "");
}

// Run only by the next test, in a child process, in this order: the first leaves a file in its
// directory, the second checks that the directory went with the first test.
fs::path g_left_dir;

TEST(TestSupport, DISABLED_LeavesAFile) {
  g_left_dir = writeTempFile("left.txt", "x").parent_path();
  std::printf("DIR=%s\n", g_left_dir.c_str());
}

TEST(TestSupport, DISABLED_FindsThePreviousDirectoryGone) {
  ASSERT_FALSE(g_left_dir.empty()) << "DISABLED_LeavesAFile did not run first";
  EXPECT_FALSE(fs::exists(g_left_dir)) << g_left_dir << " was left behind";
  std::printf("CHECKED\n");
}

TEST(TestSupport, TheTestDirectoryIsRemovedWhenTheTestEnds) {
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  const fs::path out = tempPath("child.txt");
  const std::string cmd = "'" + self +
                          "' --gtest_also_run_disabled_tests"
                          " --gtest_filter='TestSupport.DISABLED_*' > '" +
                          out.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  const std::string text = readTextFile(out);
  ASSERT_EQ(status, 0) << text;
  ASSERT_NE(text.find("CHECKED"), std::string::npos) << text;
  const std::size_t at = text.find("DIR=");
  ASSERT_NE(at, std::string::npos) << text;
  const fs::path child_dir = text.substr(at + 4, text.find('\n', at) - at - 4);
  EXPECT_NE(child_dir.filename().string().find("_TestSupport_DISABLED_LeavesAFile"),
            std::string::npos)
      << child_dir;
  EXPECT_FALSE(fs::exists(child_dir)) << child_dir << " was left behind";
}

}  // namespace
}  // namespace motomu::test_support
