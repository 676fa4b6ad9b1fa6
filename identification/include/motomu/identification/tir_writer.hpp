#pragma once
/// @file tir_writer.hpp
/// FITTED.tir: the base `.tir` file with fitted values replaced in place. Every other byte of
/// the base file (comments, alignment, other sections, line ends) is kept: on the line of each
/// key only the number is replaced (padded to keep a trailing comment's column when it is
/// shorter). A fitted key missing from the base file is added at the end of its section
/// (mfParameters()' section; a missing section is appended). Numbers are written in the
/// shortest form that reads back to the same double, so readTirFile() of the result gives
/// exactly the fitted values.

#include <map>
#include <string>

#include "motomu/tyre/tyre.hpp"

namespace motomu::identification {

/// The text of `base` (parsed from `base_text`) with `values` (upper-case `.tir` key -> value)
/// written in; `comment`, if not empty, becomes '$'-comment lines at the top.
/// @throws std::invalid_argument for a non-finite value or a key that is a string in the base.
std::string fittedTirText(const std::string& base_text, const TirFile& base,
                          const std::map<std::string, double>& values, const std::string& comment);

/// Reads `base_path` and returns fittedTirText() of it.
/// @throws InputError if the base cannot be read.
std::string fittedTirFromFile(const std::string& base_path,
                              const std::map<std::string, double>& values,
                              const std::string& comment);

/// Reads `base_path`, writes the fitted file to `out_path` (core/output_file.hpp: a temporary,
/// renamed when complete).
/// @throws InputError if the base cannot be read or `out_path` cannot be written.
void writeFittedTir(const std::string& base_path, const std::string& out_path,
                    const std::map<std::string, double>& values, const std::string& comment);

/// Shortest decimal text of a finite double that parses back to the same value.
std::string formatNumber(double value);

}  // namespace motomu::identification
