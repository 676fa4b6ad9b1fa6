/// @file tir_writer.cpp
/// FITTED.tir: the base file with the fitted numbers replaced in place.
#include "motomu/identification/tir_writer.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "motomu/core/error.hpp"
#include "motomu/core/output_file.hpp"
#include "motomu/identification/mf_parameters.hpp"

namespace motomu::identification {

std::string formatNumber(double value) {
  if (!std::isfinite(value)) throw std::invalid_argument("formatNumber: value is not finite");
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, value);  // shortest round trip
  std::string s(buf, res.ptr);
  // A .tir number is plain decimal; to_chars gives e.g. "1e-05", "25.939", "3": all accepted.
  return s;
}

namespace {

/// Lines of the text, each with its line end ("\n", "\r\n" or none for the last).
std::vector<std::pair<std::string, std::string>> splitLines(const std::string& text) {
  std::vector<std::pair<std::string, std::string>> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t nl = text.find('\n', start);
    if (nl == std::string::npos) {
      lines.emplace_back(text.substr(start), "");
      break;
    }
    std::string body = text.substr(start, nl - start);
    std::string end = "\n";
    if (!body.empty() && body.back() == '\r') body.pop_back(), end = "\r\n";
    lines.emplace_back(body, end);
    start = nl + 1;
  }
  return lines;
}

/// The line with the number after '=' replaced; the comment keeps its column when possible.
std::string replaceValue(const std::string& line, const std::string& number) {
  const std::size_t eq = line.find('=');
  std::size_t b = line.find_first_not_of(" \t", eq + 1);
  if (b == std::string::npos) b = line.size();
  std::size_t e = line.find_first_of(" \t$!", b);
  if (e == std::string::npos) e = line.size();
  std::size_t rest = e;  // spaces after the old number up to the comment
  while (rest < line.size() && (line[rest] == ' ' || line[rest] == '\t')) ++rest;
  const std::size_t old_width = rest - b;  // number + padding
  std::string out = line.substr(0, b) + number;
  if (rest < line.size()) {  // a trailing comment
    out += std::string(number.size() + 1 <= old_width ? old_width - number.size() : 1, ' ');
    out += line.substr(rest);
  }
  return out;
}

}  // namespace

std::string fittedTirText(const std::string& base_text, const TirFile& base,
                          const std::map<std::string, double>& values, const std::string& comment) {
  const bool bom = base_text.compare(0, 3, "\xEF\xBB\xBF") == 0;
  auto lines = splitLines(bom ? base_text.substr(3) : base_text);
  const std::string eol =
      lines.empty() || lines.front().second.empty() ? "\n" : lines.front().second;
  // Keys missing from the base: appended after the last key of their section.
  std::map<std::string, std::vector<std::string>> additions;
  for (const auto& [key, value] : values) {
    const std::string number = formatNumber(value);
    if (base.strings.count(key))
      throw std::invalid_argument(key + ": the base file holds a string for it, not a number");
    const int line = base.lineOf(key);
    if (line > 0 && line <= static_cast<int>(lines.size())) {
      lines[line - 1].first = replaceValue(lines[line - 1].first, number);
      continue;
    }
    const MfParameterInfo* in = findMfParameter(key);
    const std::string section = in ? in->section : "SCALING_COEFFICIENTS";
    additions[section].push_back(key + " = " + number + " $fitted (not in the base file)");
  }
  std::map<int, std::vector<std::string>> insert_after;  // line index -> new lines
  std::vector<std::string> new_sections;
  for (const auto& [section, entries] : additions) {
    int last = 0;
    for (const auto& [key, sec] : base.sections) {
      if (sec == section) last = std::max(last, base.lineOf(key));
    }
    if (last > 0) {
      for (const std::string& e : entries) insert_after[last - 1].push_back(e);
    } else {
      new_sections.push_back("[" + section + "]");
      for (const std::string& e : entries) new_sections.push_back(e);
    }
  }
  std::string out = bom ? "\xEF\xBB\xBF" : "";
  if (!comment.empty()) {
    std::istringstream c(comment);
    std::string l;
    while (std::getline(c, l)) out += "$ " + l + eol;
  }
  for (std::size_t i = 0; i < lines.size(); ++i) {
    out += lines[i].first;
    out += lines[i].second.empty() && (insert_after.count(static_cast<int>(i)) ||
                                       (i + 1 == lines.size() && !new_sections.empty()))
               ? eol
               : lines[i].second;
    auto it = insert_after.find(static_cast<int>(i));
    if (it != insert_after.end()) {
      for (const std::string& e : it->second) out += e + eol;
    }
  }
  for (const std::string& l : new_sections) out += l + eol;
  return out;
}

std::string fittedTirFromFile(const std::string& base_path,
                              const std::map<std::string, double>& values,
                              const std::string& comment) {
  std::ifstream in(base_path, std::ios::binary);
  if (!in) throw InputError(base_path, 0, "", "cannot open the tyre property file");
  std::ostringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  const TirFile base = parseTirText(text, base_path);
  return fittedTirText(text, base, values, comment);
}

void writeFittedTir(const std::string& base_path, const std::string& out_path,
                    const std::map<std::string, double>& values, const std::string& comment) {
  writeFileAtomically(out_path, fittedTirFromFile(base_path, values, comment), "--out");
}

}  // namespace motomu::identification
