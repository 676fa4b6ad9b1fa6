#pragma once
/// @file output_guard.hpp
/// The check every command makes before it reads or computes anything: no output path names an
/// input file or another output (docs/reliability.md, "Outputs over inputs").

#include <string>
#include <vector>

namespace motomu {

/// A path given on the command line (or taken from an input) and the option that named it.
struct NamedPath {
  std::string path;    ///< empty: not given (skipped)
  std::string option;  ///< e.g. "--out", "SIGNAL", "--truth (default: OUT.truth.csv)"
};

/// True when `a` and `b` are the same file: by device and inode when both exist, else by
/// their canonical paths (symbolic links of the existing part resolved, "." and ".." removed).
bool sameFile(const std::string& a, const std::string& b);

/// Refuses outputs that would replace an input or each other, and outputs that are
/// directories. Each output is compared with every input and with every other output.
/// @throws InputError("command line", 0, OUTPUT_OPTION, "'OUT' is the same file as
///   INPUT_OPTION 'IN': expected a different file ...") naming both options.
void checkOutputPaths(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs);

}  // namespace motomu
