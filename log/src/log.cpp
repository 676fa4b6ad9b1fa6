/// @file log.cpp
/// Measurement log CSV (log.hpp): %.17g numbers, strict reader.
#include "motomu/log/log.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "motomu/core/csv_reader.hpp"
#include "motomu/core/error.hpp"
#include "motomu/core/output_file.hpp"

namespace motomu {

namespace {
const char* const kSampleColumns[] = {"t", "T1", "T2", "ax", "omega1", "omega2"};
const char* const kTruthColumns[] = {"vx",     "omega1_true", "omega2_true", "mu_max", "lambda_mux",
                                     "kappa1", "kappa2",      "Fx1",         "Fx2",    "Fz1",
                                     "Fz2",    "mu1",         "mu2"};
constexpr int kTruthCount = sizeof(kTruthColumns) / sizeof(kTruthColumns[0]);

double* truthField(TruthSample& s, int i) {
  double* fields[kTruthCount] = {&s.vx,     &s.omega1, &s.omega2, &s.mu_max, &s.lambda_mux,
                                 &s.kappa1, &s.kappa2, &s.fx1,    &s.fx2,    &s.fz1,
                                 &s.fz2,    &s.mu1,    &s.mu2};
  return fields[i];
}
}  // namespace

void writeLogCsv(const MeasurementLog& log, const std::string& path) {
  const bool truth = log.hasTruth();
  if (!log.truth.empty() && !truth) {
    throw std::invalid_argument("writeLogCsv: " + std::to_string(log.truth.size()) +
                                " truth rows for " + std::to_string(log.samples.size()) +
                                " samples");
  }
  fmt::memory_buffer buf;
  // Written beside the path and renamed when complete (core/output_file.hpp): a failed write
  // leaves no truncated log under the final name.
  OutputFile f(path);
  auto flush = [&]() {
    f.write(std::string_view(buf.data(), buf.size()));
    buf.clear();
  };
  for (std::size_t k = 0; k < log.conditions.size(); ++k) {
    const std::size_t row = log.conditions[k].row;
    if (row >= log.samples.size() || (k > 0 && row <= log.conditions[k - 1].row)) {
      throw std::invalid_argument("writeLogCsv: condition rows must increase within the log");
    }
  }
  const bool conditions = !log.conditions.empty();
  std::size_t next_condition = 0;
  std::string header = "t,T1,T2,ax,omega1,omega2";
  if (truth) {
    for (const char* c : kTruthColumns) header += std::string(",") + c;
  }
  if (conditions) header += ",wet_class,water_height_mm,wet_confidence,wet_water_probability";
  header += "\n";
  fmt::format_to(std::back_inserter(buf), "{}", header);
  for (std::size_t i = 0; i < log.samples.size(); ++i) {
    const Sample& s = log.samples[i];
    // What readLogCsv refuses is never written: a time that is not finite or not increasing,
    // an infinite measurement (NaN is "missing" and stays).
    const double values[] = {s.T1, s.T2, s.ax, s.omega1, s.omega2};
    bool infinite = false;
    for (double v : values) infinite = infinite || std::isinf(v);
    if (!std::isfinite(s.t) || (i > 0 && !(s.t > log.samples[i - 1].t)) || infinite) {
      throw InputError(path, 0, "--out",
                       fmt::format("row {} (t = {:.17g}) has {}: the log reader would refuse it, "
                                   "nothing written",
                                   i + 1, s.t,
                                   infinite ? "an infinite measurement"
                                            : "a time that is not finite or not increasing"));
    }
    fmt::format_to(std::back_inserter(buf), "{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}", s.t,
                   s.T1, s.T2, s.ax, s.omega1, s.omega2);
    if (truth) {
      TruthSample tr = log.truth[i];
      for (int c = 0; c < kTruthCount; ++c) {
        fmt::format_to(std::back_inserter(buf), ",{:.17g}", *truthField(tr, c));
      }
    }
    if (conditions) {
      if (next_condition < log.conditions.size() && log.conditions[next_condition].row == i) {
        const ConditionSample& c = log.conditions[next_condition++];
        fmt::format_to(std::back_inserter(buf), ",{},{:.17g},{:.17g},", c.wet_class,
                       c.water_height_mm, c.wet_confidence);
        if (!std::isnan(c.wet_water_probability)) {
          fmt::format_to(std::back_inserter(buf), "{:.17g}", c.wet_water_probability);
        }
      } else {
        fmt::format_to(std::back_inserter(buf), ",,,,");
      }
    }
    buf.push_back('\n');
    if (buf.size() > (1 << 16)) flush();
  }
  flush();
  f.commit();
}

MeasurementLog readLogCsv(const std::string& path) {
  const detail::CsvTable csv = detail::readCsv(path, /*allow_nan=*/true);
  int sample_col[6];
  for (int i = 0; i < 6; ++i) {
    sample_col[i] = csv.column(kSampleColumns[i]);
    if (sample_col[i] < 0) {
      throw InputError(path, csv.header_line, kSampleColumns[i],
                       "missing required column (a log has t,T1,T2,ax,omega1,omega2)");
    }
  }
  int truth_col[kTruthCount];
  bool truth = true;
  for (int i = 0; i < kTruthCount; ++i) {
    truth_col[i] = csv.column(kTruthColumns[i]);
    truth = truth && truth_col[i] >= 0;
  }
  const int wet_col[3] = {csv.column("wet_class"), csv.column("water_height_mm"),
                          csv.column("wet_confidence")};
  const bool conditions = wet_col[0] >= 0 && wet_col[1] >= 0 && wet_col[2] >= 0;
  const int water_col = csv.column("wet_water_probability");
  MeasurementLog log;
  log.samples.reserve(csv.rows.size());
  if (truth) log.truth.reserve(csv.rows.size());
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const std::vector<double>& row = csv.rows[r];
    Sample s;
    s.t = row[sample_col[0]];
    if (!std::isfinite(s.t)) {
      throw InputError(path, csv.lines[r], "t",
                       "column " + std::to_string(sample_col[0] + 1) +
                           ": time must be a finite number (not missing)");
    }
    if (!log.samples.empty() && !(s.t > log.samples.back().t)) {
      std::ostringstream msg;
      msg << "column " << (sample_col[0] + 1) << ": t must increase strictly, got "
          << fmt::format("{:.17g}", s.t) << " after "
          << fmt::format("{:.17g}", log.samples.back().t);
      throw InputError(path, csv.lines[r], "t", msg.str());
    }
    s.T1 = row[sample_col[1]];
    s.T2 = row[sample_col[2]];
    s.ax = row[sample_col[3]];
    s.omega1 = row[sample_col[4]];
    s.omega2 = row[sample_col[5]];
    log.samples.push_back(s);
    if (truth) {
      TruthSample tr;
      for (int c = 0; c < kTruthCount; ++c) *truthField(tr, c) = row[truth_col[c]];
      log.truth.push_back(tr);
    }
    if (conditions && !std::isnan(row[wet_col[0]])) {
      ConditionSample c;
      c.row = r;
      const double k = row[wet_col[0]];
      if (!(k >= -1 && k <= 3 && k == std::floor(k))) {
        throw InputError(path, csv.lines[r], "wet_class",
                         "expected -1 (no class), 0 dry, 1 damp, 2 wet or 3 ponding");
      }
      c.wet_class = static_cast<int>(k);
      c.water_height_mm = row[wet_col[1]];
      c.wet_confidence = row[wet_col[2]];
      if (!(c.water_height_mm >= 0.0)) {
        throw InputError(path, csv.lines[r], "water_height_mm", "expected a number >= 0");
      }
      if (!(c.wet_confidence >= 0.0 && c.wet_confidence <= 1.0)) {
        throw InputError(path, csv.lines[r], "wet_confidence", "expected a number in [0, 1]");
      }
      if (water_col >= 0) {
        c.wet_water_probability = row[water_col];
        if (!std::isnan(c.wet_water_probability) &&
            !(c.wet_water_probability >= 0.0 && c.wet_water_probability <= 1.0)) {
          throw InputError(path, csv.lines[r], "wet_water_probability",
                           "expected a number in [0, 1] or an empty field");
        }
      }
      log.conditions.push_back(c);
    }
  }
  return log;
}

}  // namespace motomu
