/// @file fuzz_log_csv.cpp
/// The measurement log reader (readLogCsv, the CSV reader the torque files share): only
/// InputError may leave it, and an accepted log has finite, strictly increasing times.
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "fuzz_support.hpp"
#include "motomu/core/error.hpp"
#include "motomu/log/log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = motomu::fuzz::writeInput(data, size, "fuzz_log.csv");
  try {
    const motomu::MeasurementLog log = motomu::readLogCsv(path);
    for (std::size_t i = 0; i < log.samples.size(); ++i) {
      if (!std::isfinite(log.samples[i].t)) std::abort();
      if (i > 0 && !(log.samples[i].t > log.samples[i - 1].t)) std::abort();
    }
    if (!log.truth.empty() && log.truth.size() != log.samples.size()) std::abort();
  } catch (const motomu::InputError&) {
  }
  return 0;
}
