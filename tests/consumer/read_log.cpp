/// @file read_log.cpp
/// Reading a log from C++ (docs/architecture.md, "Reading a log from C++"): a canonical log
/// (what `motomu simulate` and `motomu import` write) with readLogCsv(), or a logger's own CSV
/// with its description (docs/log_import.md) with importLog(), replayed through the shipped
/// `ekf` config. Usage: `read_log LOG.csv` or `read_log RIDE.csv RIDE.yaml`. Prints the samples
/// read and the last estimate; exits 2 on bad input (the error names file, line and column).
#include <cstdio>
#include <memory>
#include <string>

#include "motomu/core/data_dir.hpp"
#include "motomu/core/error.hpp"
#include "motomu/estimators/registry.hpp"
#include "motomu/log/log.hpp"
#include "motomu/log/log_format.hpp"

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) {
    std::fprintf(stderr, "usage: read_log LOG.csv | read_log RIDE.csv RIDE.yaml\n");
    return 2;
  }
  try {
    // docs:begin
    motomu::MeasurementLog log;
    if (argc == 2) {
      log = motomu::readLogCsv(argv[1]);  // t,T1,T2,ax,omega1,omega2 [+ truth columns]
    } else {
      const motomu::LogFormat format = motomu::LogFormat::fromYamlFile(argv[2]);
      motomu::ImportReport report;  // rows read, values per signal, samples left missing
      log = motomu::importLog(argv[1], format, &report);
      std::printf("imported %ld rows, %.3f s\n", report.rows, report.t_last - report.t_first);
    }
    auto ekf = motomu::estimatorRegistry().buildFromFile(
        motomu::dataPath("benchmarks/estimators/ekf.yaml"));
    motomu::Estimate e;
    for (const motomu::Sample& s : log.samples) e = ekf->update(s);  // NaN fields: missing
    std::printf("%zu samples%s, last mu_max %.3f +- %.3f (%s)\n", log.samples.size(),
                log.hasTruth() ? " with truth" : "", e.mu_max, e.mu_sigma,
                motomu::toString(e.status));
    // docs:end
    return 0;
  } catch (const motomu::InputError& error) {  // file, line and column of the bad input
    std::fprintf(stderr, "read_log: %s\n", error.what());
    return 2;
  }
}
