/// @file temp_files.cpp
/// The temporary directories of temp_files.hpp and the GoogleTest listener that removes them.
#include "temp_files.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace motomu::test_support {
namespace {

namespace fs = std::filesystem;

/// Who owns a directory: a test ("Suite.Test"), a suite ("Suite") or the process ("").
struct Owner {
  enum class Kind { kTest, kSuite, kProcess } kind;
  std::string name;
  bool operator<(const Owner& o) const { return kind != o.kind ? kind < o.kind : name < o.name; }
};

/// The directories made so far, by owner; removed by the listener when the owner ends.
class Registry : public ::testing::EmptyTestEventListener {
 public:
  static Registry& instance() {
    // Owned by GoogleTest's listener list once appended (it deletes it at exit).
    static Registry* r = new Registry;
    return *r;
  }

  fs::path dirFor(const Owner& owner, const std::string& leaf) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!appended_) {
      ::testing::UnitTest::GetInstance()->listeners().Append(this);
      appended_ = true;
    }
    const fs::path d = fs::temp_directory_path() /
                       ("motomu_" + std::to_string(static_cast<long>(::getpid())) + "_" + leaf);
    fs::create_directories(d);
    dirs_[owner].insert(d.string());
    return d;
  }

  void OnTestEnd(const ::testing::TestInfo& info) override {
    removeOwned({Owner::Kind::kTest, std::string(info.test_suite_name()) + "." + info.name()});
  }
  void OnTestSuiteEnd(const ::testing::TestSuite& suite) override {
    removeOwned({Owner::Kind::kSuite, suite.name()});
  }
  void OnTestProgramEnd(const ::testing::UnitTest&) override {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [owner, dirs] : dirs_) removeAll(dirs);
    dirs_.clear();
  }

 private:
  void removeOwned(const Owner& owner) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = dirs_.find(owner);
    if (it == dirs_.end()) return;
    removeAll(it->second);
    dirs_.erase(it);
  }
  static void removeAll(const std::set<std::string>& dirs) {
    for (const std::string& d : dirs) {
      std::error_code ec;  // a test may have removed it, or made it unreadable: not fatal
      fs::remove_all(d, ec);
    }
  }

  std::mutex mutex_;
  bool appended_ = false;
  std::map<Owner, std::set<std::string>> dirs_;
};

/// A file-name piece from a test or suite name (parameterised names hold '/').
std::string leafName(std::string s) {
  for (char& c : s) {
    if (c == '/' || c == '\\' || c == ' ') c = '_';
  }
  return s;
}

}  // namespace

fs::path testDir() {
  const ::testing::UnitTest* unit = ::testing::UnitTest::GetInstance();
  if (const ::testing::TestInfo* info = unit->current_test_info()) {
    const std::string suite = info->test_suite_name();
    return Registry::instance().dirFor({Owner::Kind::kTest, suite + "." + info->name()},
                                       leafName(suite + "_" + info->name()));
  }
  if (const ::testing::TestSuite* suite = unit->current_test_suite()) {
    return Registry::instance().dirFor({Owner::Kind::kSuite, suite->name()},
                                       leafName(suite->name()));
  }
  return Registry::instance().dirFor({Owner::Kind::kProcess, ""}, "process");
}

fs::path tempDir(const std::string& name) {
  const fs::path d = testDir() / name;
  fs::create_directories(d);
  return d;
}

fs::path tempPath(const std::string& name) {
  const fs::path p = testDir() / name;
  fs::create_directories(p.parent_path());
  return p;
}

void writeTextFile(const fs::path& path, const std::string& text) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write the test file " + path.string());
}

fs::path writeTempFile(const std::string& name, const std::string& text) {
  const fs::path p = tempPath(name);
  writeTextFile(p, text);
  return p;
}

std::string readTextFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path scratchDir(const std::string& name) {
  return Registry::instance().dirFor({Owner::Kind::kProcess, ""}, leafName(name));
}

}  // namespace motomu::test_support
