/// @file fit_data.cpp
/// POINTS.csv reader for Magic Formula fits.
#include "motomu/identification/fit_data.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string_view>

#include "motomu/core/error.hpp"

namespace motomu::identification {

const char* toString(FitTarget target) { return target == FitTarget::kForce ? "Fx" : "mu"; }

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

/// A whole field as a finite number (no NaN, no infinity, nothing left over).
bool parseNumber(std::string_view field, double* out) {
  field = trim(field);
  if (field.empty()) return false;
  const char* begin = field.data();
  const char* end = begin + field.size();
  if (*begin == '+') ++begin;
  const auto res = std::from_chars(begin, end, *out);
  return res.ec == std::errc() && res.ptr == end && std::isfinite(*out);
}

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = s.find(',', start);
    if (comma == std::string_view::npos) {
      fields.push_back(trim(s.substr(start)));
      return fields;
    }
    fields.push_back(trim(s.substr(start, comma - start)));
    start = comma + 1;
  }
}

enum Column { kFz, kKappa, kFx, kMu, kGamma, kVx, kP, kWeight, kColumnCount };
const char* kNames[kColumnCount] = {"Fz", "kappa", "Fx", "mu", "gamma", "Vx", "P", "weight"};
const char* kExpected = "Fz,kappa and Fx or mu; optional gamma,Vx,P,weight";

}  // namespace

FitData parseFitData(const std::string& text, const std::string& name) {
  FitData data;
  data.source = name;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  int index[kColumnCount];
  for (int& i : index) i = -1;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string_view t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    const std::vector<std::string_view> fields = split(t);
    if (header.empty()) {
      for (std::size_t c = 0; c < fields.size(); ++c) {
        const std::string col(fields[c]);
        int known = -1;
        for (int k = 0; k < kColumnCount; ++k) {
          if (col == kNames[k]) known = k;
        }
        if (col.empty())
          throw InputError(name, line_no, "",
                           "header: column " + std::to_string(c + 1) + " has no name");
        if (known < 0)
          throw InputError(name, line_no, col,
                           std::string("header: unknown column (expected ") + kExpected + ")");
        if (index[known] >= 0) throw InputError(name, line_no, col, "header: duplicate column");
        index[known] = static_cast<int>(c);
        header.push_back(col);
      }
      if (index[kFz] < 0 || index[kKappa] < 0)
        throw InputError(name, line_no, index[kFz] < 0 ? "Fz" : "kappa",
                         std::string("header: missing column (expected ") + kExpected + ")");
      if ((index[kFx] >= 0) == (index[kMu] >= 0))
        throw InputError(name, line_no, index[kFx] >= 0 ? "mu" : "Fx",
                         index[kFx] >= 0
                             ? "header: both Fx and mu given: expected exactly one of them"
                             : "header: expected a column Fx (N) or mu (Fx/Fz)");
      data.target = index[kFx] >= 0 ? FitTarget::kForce : FitTarget::kFriction;
      continue;
    }
    if (fields.size() != header.size())
      throw InputError(name, line_no, "",
                       "expected " + std::to_string(header.size()) +
                           " comma-separated values (as the header), got " +
                           std::to_string(fields.size()));
    double v[kColumnCount] = {0, 0, 0, 0, 0, 10.0, 0, 1.0};
    for (int k = 0; k < kColumnCount; ++k) {
      if (index[k] < 0) continue;
      const std::string_view f = fields[static_cast<std::size_t>(index[k])];
      if (!parseNumber(f, &v[k]))
        throw InputError(name, line_no, kNames[k],
                         "expected a finite number in column " + std::to_string(index[k] + 1) +
                             ", got '" + std::string(f) + "'");
    }
    // Plausible ranges for every column (docs/identification.md): finite but absurd numbers
    // (mu = 1e200, Fz = 1e10) would overflow the residuals or the Jacobian.
    const auto range = [&](int k, bool ok, const std::string& expected) {
      if (ok || index[k] < 0) return;
      char got[64];
      std::snprintf(got, sizeof got, "%.12g", v[k]);
      throw InputError(
          name, line_no, kNames[k],
          "expected " + expected + " in column " + std::to_string(index[k] + 1) + ", got " + got);
    };
    range(kFz, v[kFz] > 0 && v[kFz] <= kMaxFitLoad, "a load in (0, 1e5] N");
    range(kKappa, std::abs(v[kKappa]) <= 10.0, "a slip in [-10, 10]");
    range(kMu, std::abs(v[kMu]) <= kMaxFitMu, "a friction coefficient in [-5, 5]");
    range(kFx, std::abs(v[kFx]) <= kMaxFitMu * v[kFz], "a force with |Fx| <= 5 Fz");
    range(kGamma, std::abs(v[kGamma]) <= 1.5, "a camber in [-1.5, 1.5] rad");
    range(kVx, std::abs(v[kVx]) <= 1000.0, "a speed in [-1000, 1000] m/s");
    range(kP, v[kP] == 0 || (v[kP] >= 1e4 && v[kP] <= 1e7),
          "a pressure of 0 Pa (the file's INFLPRES) or in [1e4, 1e7] Pa");
    range(kWeight, v[kWeight] >= 1e-12 && v[kWeight] <= 1e12, "a weight in [1e-12, 1e12]");
    FitPoint p;
    p.fz = v[kFz];
    p.kappa = v[kKappa];
    p.gamma = v[kGamma];
    p.vx = v[kVx];
    p.pressure = v[kP];
    p.value = data.target == FitTarget::kForce ? v[kFx] : v[kMu];
    p.weight = v[kWeight];
    p.line = line_no;
    data.points.push_back(p);
  }
  if (header.empty())
    throw InputError(name, 0, "", std::string("empty file: expected a header (") + kExpected + ")");
  if (data.points.empty()) throw InputError(name, 0, "", "no data points after the header");
  return data;
}

FitData readFitData(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open the points file");
  std::ostringstream buf;
  buf << in.rdbuf();
  return parseFitData(buf.str(), path);
}

}  // namespace motomu::identification
