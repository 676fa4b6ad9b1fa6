/// @file cmd_import.cpp
/// `motomu import RIDE.csv --format RIDE.yaml --out LOG.csv`: reads a logger CSV as its log
/// description says (columns, units, time, rates; docs/log_import.md), aligns every signal on
/// the description's rate by zero-order hold and writes the canonical log
/// t,T1,T2,ax,omega1,omega2 (%.17g) that `motomu estimate --log` reads. Prints per signal the
/// column, unit, values read and output samples left missing.
/// Exit codes: 0 ok, 2 bad input (the message names file, line and key).
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "command.hpp"
#include "motomu/core/error.hpp"
#include "motomu/core/output_guard.hpp"
#include "motomu/log/log.hpp"
#include "motomu/log/log_format.hpp"

namespace {

struct Options {
  std::string log;
  std::string format;
  std::string out;
  bool quiet = false;
};

int run(const Options& o) {
  motomu::checkOutputPaths({{o.log, "LOG"}, {o.format, "--format"}}, {{o.out, "--out"}});
  const motomu::LogFormat format = motomu::LogFormat::fromYamlFile(o.format);
  motomu::ImportReport report;
  const motomu::MeasurementLog log = motomu::importLog(o.log, format, &report);
  motomu::writeLogCsv(log, o.out);
  if (o.quiet) return 0;
  char line[256];
  std::snprintf(line, sizeof line, "import     %s: %ld rows, t = %.6g .. %.6g s\n", o.log.c_str(),
                report.rows, report.t_first, report.t_last);
  std::cout << line;
  std::snprintf(line, sizeof line, "grid       %.6g Hz, %zu samples, hold at most %.6g s\n",
                format.rate, log.samples.size(), format.max_hold);
  std::cout << line;
  for (std::size_t i = 0; i < format.signals.size(); ++i) {
    const motomu::SignalSource& s = format.signals[i];
    std::snprintf(line, sizeof line, "%-10s %s [%s%s]: %ld values, %ld samples missing\n",
                  s.signal.c_str(), s.column.c_str(), s.unit.c_str(),
                  s.brake_pressure ? ", brake pressure" : "", report.samples[i], report.missing[i]);
    std::cout << line;
  }
  std::cout << "log        " << o.out << " (" << log.samples.size() << " rows)\n";
  return 0;
}

motomu::cli::CommandRegistrar reg(35, [](CLI::App& app) {
  auto* sub = app.add_subcommand(
      "import", "Convert a logger CSV (described by a YAML file) into the canonical log CSV");
  auto opts = std::make_shared<Options>();
  sub->add_option("log", opts->log, "logger CSV file")->required();
  sub->add_option("--format,-f", opts->format, "log description YAML (docs/log_import.md)")
      ->required();
  sub->add_option("--out,-o", opts->out, "canonical log CSV to write")->required();
  sub->add_flag("--quiet,-q", opts->quiet, "no summary");
  return std::function<int()>([opts] { return run(*opts); });
});

}  // namespace
