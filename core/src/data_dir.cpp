/// @file data_dir.cpp
#include "motomu/core/data_dir.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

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

}  // namespace

std::vector<std::string> dataDirCandidates() {
  std::vector<std::string> out;
  if (const char* env = environmentDir()) out.emplace_back(env);
  const auto& relative = relativeCandidates();
  out.insert(out.end(), relative.begin(), relative.end());
  out.emplace_back(MOTOMU_INSTALL_DATA_DIR);
  return out;
}

std::string dataDir() {
  if (const char* env = environmentDir()) return env;
  // The build tree's share/motomu is a link: name files by their real (source) path.
  for (const std::string& dir : relativeCandidates()) {
    if (!holdsData(dir)) continue;
    std::error_code ec;
    const fs::path real = fs::canonical(dir, ec);
    return ec ? dir : real.string();
  }
  return MOTOMU_INSTALL_DATA_DIR;
}

std::string dataPath(const std::string& relative) {
  return (fs::path(dataDir()) / relative).lexically_normal().string();
}

}  // namespace motomu
