/// @file output_guard.cpp
/// checkOutputPaths (output_guard.hpp).
#include "motomu/core/output_guard.hpp"

#include <sys/stat.h>

#include <filesystem>

#include "motomu/core/error.hpp"

namespace motomu {

bool sameFile(const std::string& a, const std::string& b) {
  struct stat sa {
  }, sb{};
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0) {
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  }
  namespace fs = std::filesystem;
  std::error_code ea, eb;
  const fs::path ca = fs::weakly_canonical(fs::absolute(a, ea), ea);
  const fs::path cb = fs::weakly_canonical(fs::absolute(b, eb), eb);
  if (ea || eb)
    return fs::absolute(a, ea).lexically_normal() == fs::absolute(b, eb).lexically_normal();
  return ca == cb;
}

void checkOutputPaths(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs) {
  std::error_code ec;
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const NamedPath& out = outputs[i];
    if (out.path.empty()) continue;
    if (std::filesystem::is_directory(out.path, ec)) {
      throw InputError("command line", 0, out.option,
                       "'" + out.path + "' is a directory: expected a file name");
    }
    for (const NamedPath& in : inputs) {
      if (in.path.empty() || !sameFile(out.path, in.path)) continue;
      throw InputError("command line", 0, out.option,
                       "'" + out.path + "' is the same file as the input " + in.option + " '" +
                           in.path +
                           "': expected a different file (an output never replaces an "
                           "input)");
    }
    for (std::size_t j = 0; j < i; ++j) {
      const NamedPath& other = outputs[j];
      if (other.path.empty() || !sameFile(out.path, other.path)) continue;
      throw InputError("command line", 0, out.option,
                       "'" + out.path + "' is the same file as the output " + other.option + " '" +
                           other.path + "': expected a different file for each output");
    }
  }
}

}  // namespace motomu
