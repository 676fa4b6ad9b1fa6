#pragma once
/// @file csv_reader.hpp
/// Strict numeric CSV reader (used by the log reader and the manoeuvre reader): a header line of
/// column names, then rows of numbers. Blank lines and lines starting with '#' are skipped, CRLF
/// and a leading UTF-8 byte-order mark are accepted. Errors are InputError(file, line, column name,
/// what).

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "motomu/core/error.hpp"

namespace motomu::detail {

struct CsvTable {
  std::string path;
  std::vector<std::string> columns;
  int header_line = 0;
  std::vector<int> lines;                 ///< file line of each row
  std::vector<std::vector<double>> rows;  ///< rows[i][column]

  /// Index of a column, -1 if absent.
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (columns[i] == name) return static_cast<int>(i);
    }
    return -1;
  }
};

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

/// Parses one field. Empty and "nan" (any case) give NaN when `allow_nan`; infinities and
/// anything that is not entirely a number are errors.
inline bool parseField(std::string_view field, bool allow_nan, double* out) {
  field = trim(field);
  if (field.empty()) {
    *out = std::numeric_limits<double>::quiet_NaN();
    return allow_nan;
  }
  if (field.size() == 3 && (field[0] == 'n' || field[0] == 'N') &&
      (field[1] == 'a' || field[1] == 'A') && (field[2] == 'n' || field[2] == 'N')) {
    *out = std::numeric_limits<double>::quiet_NaN();
    return allow_nan;
  }
  const char* begin = field.data();
  const char* end = begin + field.size();
  if (*begin == '+') ++begin;  // from_chars does not take a leading '+'
  const auto res = std::from_chars(begin, end, *out);
  return res.ec == std::errc() && res.ptr == end && std::isfinite(*out);
}

/// Reads the whole file. `allow_nan`: empty/"nan" fields are NaN instead of an error.
inline CsvTable readCsv(const std::string& path, bool allow_nan) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open file");
  CsvTable table;
  table.path = path;
  std::string line;
  int line_no = 0;
  std::vector<std::string_view> fields;
  auto split = [&fields](std::string_view s) {
    fields.clear();
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = s.find(',', start);
      if (comma == std::string_view::npos) {
        fields.push_back(s.substr(start));
        break;
      }
      fields.push_back(s.substr(start, comma - start));
      start = comma + 1;
    }
  };
  while (std::getline(in, line)) {
    ++line_no;
    // A UTF-8 byte-order mark (files saved by Windows editors) is not part of the first field.
    if (line_no == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
    const std::string_view text = trim(line);
    if (text.empty() || text.front() == '#') continue;
    split(text);
    if (table.columns.empty()) {
      table.header_line = line_no;
      std::unordered_map<std::string, std::size_t> seen;  // linear in the column count
      for (std::size_t i = 0; i < fields.size(); ++i) {
        const std::string name(trim(fields[i]));
        if (name.empty()) {
          throw InputError(path, line_no, "",
                           "header: column " + std::to_string(i + 1) + " has no name");
        }
        const auto [first, fresh] = seen.emplace(name, i);
        if (!fresh) {
          throw InputError(path, line_no, name,
                           "header: duplicate column name (columns " +
                               std::to_string(first->second + 1) + " and " + std::to_string(i + 1) +
                               ")");
        }
        table.columns.push_back(name);
      }
      continue;
    }
    if (fields.size() != table.columns.size()) {
      std::ostringstream msg;
      msg << "expected " << table.columns.size() << " comma-separated fields (as the header), got "
          << fields.size();
      throw InputError(path, line_no, "", msg.str());
    }
    std::vector<double> row(fields.size());
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (!parseField(fields[i], allow_nan, &row[i])) {
        std::ostringstream msg;
        msg << "column " << (i + 1) << ": expected "
            << (allow_nan ? "a finite number (or empty/nan for missing)" : "a finite number")
            << ", got '" << trim(fields[i]) << "'";
        throw InputError(path, line_no, table.columns[i], msg.str());
      }
    }
    table.rows.push_back(std::move(row));
    table.lines.push_back(line_no);
  }
  if (table.columns.empty()) throw InputError(path, 0, "", "empty file: no header line");
  return table;
}

}  // namespace motomu::detail
