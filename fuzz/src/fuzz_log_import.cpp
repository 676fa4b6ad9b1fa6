/// @file fuzz_log_import.cpp
/// Logger CSV import as `motomu import` does it: the input up to its first NUL byte is the log
/// description (LogFormat::fromYamlFile), the rest the logger CSV (importLog); an input without
/// a NUL is a description with an empty CSV. Only InputError may leave them. An accepted log
/// has samples on the description's grid (t_k = t_0 + k / rate, finite, strictly increasing,
/// t_0 = 0 for origin first_row), every value finite or NaN (missing), no truth, a report with
/// per-signal counts no larger than the samples, a span of at most kMaxLogSpanS; and what
/// writeLogCsv makes of it reads back (readLogCsv) with the same number of samples (checked up
/// to 50,000 samples).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "fuzz_support.hpp"
#include "motomu/core/error.hpp"
#include "motomu/log/log.hpp"
#include "motomu/log/log_format.hpp"

namespace {
bool finiteOrNaN(double v) { return std::isfinite(v) || std::isnan(v); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto* nul = static_cast<const uint8_t*>(std::memchr(data, 0, size));
  const size_t yaml_size = nul ? static_cast<size_t>(nul - data) : size;
  const size_t csv_offset = nul ? yaml_size + 1 : size;
  const std::string yaml = motomu::fuzz::writeInput(data, yaml_size, "fuzz_format.yaml");
  const std::string csv =
      motomu::fuzz::writeInput(data + csv_offset, size - csv_offset, "fuzz_ride.csv");
  try {
    const motomu::LogFormat format = motomu::LogFormat::fromYamlFile(yaml);
    if (!(format.rate > 0 && std::isfinite(format.rate))) std::abort();
    if (format.signals.size() != 5) std::abort();
    motomu::ImportReport report;
    const motomu::MeasurementLog log = motomu::importLog(csv, format, &report);
    if (log.samples.empty() || !log.truth.empty()) std::abort();
    const double t0 = log.samples.front().t;
    if (!std::isfinite(t0)) std::abort();
    if (format.time_origin == motomu::TimeOrigin::kFirstRow && t0 != 0.0) std::abort();
    for (std::size_t k = 0; k < log.samples.size(); ++k) {
      const motomu::Sample& s = log.samples[k];
      if (!std::isfinite(s.t)) std::abort();
      if (k > 0 && !(s.t > log.samples[k - 1].t)) std::abort();
      const double grid = t0 + static_cast<double>(k) / format.rate;
      if (std::abs(s.t - grid) > 1e-9 * std::max(1.0, std::abs(grid))) std::abort();
      if (!finiteOrNaN(s.T1) || !finiteOrNaN(s.T2) || !finiteOrNaN(s.ax) ||
          !finiteOrNaN(s.omega1) || !finiteOrNaN(s.omega2))
        std::abort();
    }
    if (report.rows <= 0 || report.samples.size() != 5 || report.missing.size() != 5) std::abort();
    for (std::size_t i = 0; i < 5; ++i) {
      if (report.samples[i] < 0 || report.samples[i] > report.rows) std::abort();
      if (report.missing[i] < 0 || report.missing[i] > static_cast<long>(log.samples.size()))
        std::abort();
    }
    if (!(report.t_last >= report.t_first) ||
        !(report.t_last - report.t_first <= motomu::kMaxLogSpanS))
      std::abort();
    // What `motomu import` writes must pass motomu's own reader (up to 50,000 samples: a
    // two-row log may span 1e6 grid samples, seconds of writing and reading under ASan).
    if (log.samples.size() > 50000) return 0;
    const std::string out =
        (motomu::fuzz::scratchRoot() / "benchmarks" / "scenarios" / "fuzz_imported.csv").string();
    motomu::writeLogCsv(log, out);
    try {
      const motomu::MeasurementLog back = motomu::readLogCsv(out);
      if (back.samples.size() != log.samples.size()) std::abort();
    } catch (const motomu::InputError&) {
      std::abort();  // written, then refused
    }
  } catch (const motomu::InputError&) {
  }
  return 0;
}
