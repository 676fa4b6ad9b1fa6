#pragma once
/// @file path_checks.hpp
/// File-system queries that never throw. The throwing overloads of std::filesystem raise
/// filesystem_error for paths the OS refuses to look at (a name longer than NAME_MAX, a
/// component that is not a directory, no permission); for a reader of user input such a path is
/// simply not a readable file, reported as an InputError by the caller.
#include <filesystem>
#include <system_error>

namespace motomu {

/// True if `path` names anything (file, directory, device); false if not or not queryable.
inline bool pathExists(const std::filesystem::path& path) noexcept {
  std::error_code ec;
  return std::filesystem::exists(path, ec) && !ec;
}

/// True if `path` names a regular file (after symlinks); false if not or not queryable.
inline bool isRegularFile(const std::filesystem::path& path) noexcept {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec) && !ec;
}

/// True if `path` names a directory (after symlinks); false if not or not queryable.
inline bool isDirectory(const std::filesystem::path& path) noexcept {
  std::error_code ec;
  return std::filesystem::is_directory(path, ec) && !ec;
}

}  // namespace motomu
