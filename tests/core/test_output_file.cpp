/// @file test_output_file.cpp
/// The one output writer (core/output_file.hpp) and the output guard (core/output_guard.hpp):
/// a failed write leaves nothing under the final name and names the reason; an output that is
/// an input or another output is refused naming both options.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_runner.hpp"
#include "motomu/core/error.hpp"
#include "motomu/core/output_file.hpp"
#include "motomu/core/output_guard.hpp"

namespace motomu {
namespace {

namespace fs = std::filesystem;

fs::path dir() {
  const fs::path d = test_support::testDir();
  return d;
}

/// Every entry of `d` (names), to see that no temporary is left.
std::vector<std::string> entries(const fs::path& d) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(d)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// A fresh empty directory below the scratch directory.
fs::path freshDir(const std::string& name) {
  const fs::path d = dir() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// The error text of `f()` (an InputError expected), "" if it did not throw.
template <class F>
std::string inputError(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// Resets the write-failure hook at scope exit.
struct WriteFailure {
  explicit WriteFailure(int err) { motomu::testing::setOutputWriteFailure(err); }
  ~WriteFailure() { motomu::testing::setOutputWriteFailure(0); }
};

TEST(OutputFile, WritesUnderTheFinalNameOnlyOnCommit) {
  const fs::path d = freshDir("commit");
  const std::string path = (d / "a.csv").string();
  {
    OutputFile out(path, "--out");
    std::fprintf(out.stream(), "t,x\n");
    out.write("1,2\n");
    EXPECT_FALSE(fs::exists(path));  // only the temporary exists while writing
    EXPECT_EQ(entries(d).size(), 1u);
    out.commit();
  }
  EXPECT_EQ(test_support::readTextFile(path), "t,x\n1,2\n");
  EXPECT_EQ(entries(d), std::vector<std::string>{"a.csv"});
  // Abandoned (not committed): the earlier file stays as it was, no temporary is left.
  {
    OutputFile out(path);
    out.write("partial");
  }
  EXPECT_EQ(test_support::readTextFile(path), "t,x\n1,2\n");
  EXPECT_EQ(entries(d), std::vector<std::string>{"a.csv"});
}

TEST(OutputFile, AFullDiskLeavesNoFileAndNamesTheReason) {
  const fs::path d = freshDir("enospc");
  const std::string path = (d / "log.csv").string();
  std::string text(200000, 'x');  // more than the stream's buffer: the write itself fails
  {
    const WriteFailure full(ENOSPC);
    const std::string msg = inputError([&] { writeFileAtomically(path, text, "--out"); });
    EXPECT_NE(msg.find("No space left on device"), std::string::npos) << msg;
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("--out"), std::string::npos) << msg;
    // A small file fails at the close (the buffered data is written there).
    const std::string small = inputError([&] {
      OutputFile out(path);
      std::fprintf(out.stream(), "t\n");
      out.commit();
    });
    EXPECT_NE(small.find("No space left on device"), std::string::npos) << small;
  }
  EXPECT_TRUE(entries(d).empty());
  // An existing file is kept when its replacement fails.
  writeFileAtomically(path, "old\n");
  {
    const WriteFailure full(ENOSPC);
    EXPECT_FALSE(inputError([&] { writeFileAtomically(path, text); }).empty());
  }
  EXPECT_EQ(test_support::readTextFile(path), "old\n");
  EXPECT_EQ(entries(d), std::vector<std::string>{"log.csv"});
}

TEST(OutputFile, AWriteTheKernelRefusesIsReportedWithoutAnyHook) {
  // RLIMIT_FSIZE makes write(2) fail with EFBIG past the limit (SIGXFSZ ignored): a real
  // failure of the system call, as a full disk's ENOSPC, without root or a hook.
  const fs::path d = freshDir("efbig");
  const std::string path = (d / "big.csv").string();
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto previous = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 10000;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  const std::string msg =
      inputError([&] { writeFileAtomically(path, std::string(100000, 'y'), "--out"); });
  setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, previous);
  EXPECT_NE(msg.find(std::strerror(EFBIG)), std::string::npos) << msg;
  EXPECT_TRUE(entries(d).empty());
}

TEST(OutputFile, ADirectoryThatCannotTakeTheTemporaryIsNamed) {
  const std::string missing = (dir() / "no_such_dir" / "x.csv").string();
  const std::string msg = inputError([&] { OutputFile out(missing, "--out"); });
  EXPECT_NE(msg.find("No such file or directory"), std::string::npos) << msg;
  const std::string is_dir = inputError([&] { OutputFile out(dir().string(), "--out"); });
  EXPECT_NE(is_dir.find("is a directory"), std::string::npos) << is_dir;
}

TEST(OutputSet, AllFilesOrNone) {
  const fs::path d = freshDir("set");
  {
    OutputSet set;
    set.addText((d / "comparison.csv").string(), "a\n");
    OutputFile& last = set.add((d / "summary.json").string());
    last.write("{}\n");
    last.recordError(ENOSPC);  // as if the last file's write had failed
    const std::string msg = inputError([&] { set.commit(); });
    EXPECT_NE(msg.find("summary.json"), std::string::npos) << msg;
    EXPECT_NE(msg.find("No space left on device"), std::string::npos) << msg;
  }
  EXPECT_TRUE(entries(d).empty());  // no comparison.csv without summary.json
  OutputSet set;
  set.addText((d / "comparison.csv").string(), "a\n");
  set.addText((d / "summary.json").string(), "{}\n");
  set.commit();
  EXPECT_EQ(entries(d), (std::vector<std::string>{"comparison.csv", "summary.json"}));
}

TEST(OutputGuard, SameFileByInodeOrByCanonicalPath) {
  const fs::path d = freshDir("same");
  const std::string a = (d / "a.csv").string();
  std::ofstream(a) << "x\n";
  EXPECT_TRUE(sameFile(a, (d / "." / "a.csv").string()));
  EXPECT_TRUE(sameFile(a, (d / "sub" / ".." / "a.csv").string()));
  fs::create_hard_link(a, d / "hard.csv");
  EXPECT_TRUE(sameFile(a, (d / "hard.csv").string()));
  fs::create_symlink(a, d / "link.csv");
  EXPECT_TRUE(sameFile((d / "link.csv").string(), a));
  // Not existing yet: the same canonical path (through a symbolic link of the directory).
  fs::create_directory_symlink(d, dir() / "same_link");
  EXPECT_TRUE(sameFile((d / "new.csv").string(), (dir() / "same_link" / "new.csv").string()));
  fs::remove(dir() / "same_link");
  EXPECT_FALSE(sameFile(a, (d / "b.csv").string()));
}

TEST(OutputGuard, AnOutputOverAnInputOrAnotherOutputNamesBothOptions) {
  const fs::path d = freshDir("guard");
  const std::string in = (d / "sig.wav").string();
  std::ofstream(in) << "RIFF";
  const std::string over = inputError([&] {
    checkOutputPaths({{in, "SIGNAL"}, {"", "--speed-log"}}, {{in, "--out"}});
  });
  EXPECT_NE(over.find("key '--out'"), std::string::npos) << over;
  EXPECT_NE(over.find("the input SIGNAL"), std::string::npos) << over;
  const std::string twice = inputError([&] {
    checkOutputPaths({{in, "SIGNAL"}},
                     {{(d / "o.tir").string(), "--out"}, {(d / "./o.tir").string(), "--report"}});
  });
  EXPECT_NE(twice.find("key '--report'"), std::string::npos) << twice;
  EXPECT_NE(twice.find("the output --out"), std::string::npos) << twice;
  const std::string directory = inputError([&] { checkOutputPaths({}, {{d.string(), "--out"}}); });
  EXPECT_NE(directory.find("is a directory"), std::string::npos) << directory;
  // Different files, and empty (not given) paths: accepted.
  EXPECT_NO_THROW(checkOutputPaths({{in, "SIGNAL"}, {"", "--model"}},
                                   {{(d / "psd.csv").string(), "--out"}, {"", "--report"}}));
}

}  // namespace
}  // namespace motomu
