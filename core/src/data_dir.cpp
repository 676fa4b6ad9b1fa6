/// @file data_dir.cpp
#include "motomu/core/data_dir.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "motomu/core/package_data_dir.hpp"

namespace motomu {
namespace fs = std::filesystem;

namespace {

/// Directories of the binaries that may sit in an install prefix or the build tree: the shared
/// object holding this function (if any) and the running executable.
std::vector<fs::path> binaryDirs() {
  std::vector<fs::path> dirs;
  std::error_code ec;
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&binaryDirs), &info) != 0 && info.dli_fname != nullptr) {
    const fs::path object = fs::weakly_canonical(fs::path(info.dli_fname), ec);
    if (!ec && !object.empty()) dirs.push_back(object.parent_path());
  }
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && !exe.empty()) {
    const fs::path dir = exe.parent_path();
    if (dirs.empty() || dirs.front() != dir) dirs.push_back(dir);
  }
  return dirs;
}

/// Binary-relative candidates (computed once: the binaries do not move while running).
const std::vector<std::string>& relativeCandidates() {
  static const std::vector<std::string> candidates = [] {
    std::vector<std::string> out;
    for (fs::path dir : binaryDirs()) {
      for (int level = 0; level < 4 && !dir.empty(); ++level) {
        out.push_back((dir / MOTOMU_DATA_SUBDIR).lexically_normal().string());
        if (dir == dir.parent_path()) break;
        dir = dir.parent_path();
      }
    }
    return out;
  }();
  return candidates;
}

bool holdsData(const std::string& dir) {
  std::error_code ec;
  return fs::is_directory(fs::path(dir) / "benchmarks" / "estimators", ec);
}

const char* environmentDir() {
  const char* env = std::getenv("MOTOMU_DATA_DIR");
  return env != nullptr && *env != '\0' ? env : nullptr;
}

/// The installed package's data root (setPackageDataDir), a function-local static so that it is
/// initialised on first use, whichever static initialiser registers it.
std::string& packageDir() {
  static std::string dir;
  return dir;
}

/// `dir` by its real path when it holds the data (the build tree's share/motomu is a link: files
/// are named by their real, source path), else nothing.
std::string foundDir(const std::string& dir) {
  if (dir.empty() || !holdsData(dir)) return {};
  std::error_code ec;
  const fs::path real = fs::canonical(dir, ec);
  return ec ? dir : real.string();
}

}  // namespace

std::vector<std::string> dataDirCandidates() {
  std::vector<std::string> out;
  if (const char* env = environmentDir()) out.emplace_back(env);
  if (!packageDir().empty()) out.push_back(packageDir());
  const auto& relative = relativeCandidates();
  out.insert(out.end(), relative.begin(), relative.end());
  out.emplace_back(MOTOMU_INSTALL_DATA_DIR);
  return out;
}

std::string dataDir() {
  if (const char* env = environmentDir()) return env;
  std::string found = foundDir(packageDir());
  if (!found.empty()) return found;
  for (const std::string& dir : relativeCandidates()) {
    found = foundDir(dir);
    if (!found.empty()) return found;
  }
  return MOTOMU_INSTALL_DATA_DIR;
}

std::string dataPath(const std::string& relative) {
  return (fs::path(dataDir()) / relative).lexically_normal().string();
}

void setPackageDataDir(const std::string& dir) {
  packageDir() = dir.empty() ? std::string() : fs::path(dir).lexically_normal().string();
}

}  // namespace motomu
