/// @file cmd_import.cpp
/// `motomu import RIDE.csv --format RIDE.yaml --out LOG.csv`: reads a logger CSV as its log
/// description says (columns, units, time, rates; docs/log_import.md), aligns every signal on
/// the description's rate by zero-order hold and writes the canonical log
/// t,T1,T2,ax,omega1,omega2 (%.17g) that `motomu estimate --log` reads. Prints per signal the
/// column, unit, values read and output samples left missing; for drive torque from engine
/// torque the gear source, the samples per gear and the flagged samples (clutch open,
/// neutral, wheel too slow, no ratio fits: T2 missing); every assumption made (default
/// brake calipers, a lossless drivetrain).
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
  auto gainText = [](double gain, const std::string& origin) {
    const char* from = origin == "gain"   ? "gain"
                       : origin == "bike" ? "bike file caliper"
                                          : "ASSUMED caliper";
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.4g N m/bar, %s", gain, from);
    return std::string(buf);
  };
  if (!format.bike.empty()) std::cout << "bike       " << format.bike << "\n";
  for (std::size_t i = 0; i < format.signals.size(); ++i) {
    const motomu::SignalSource& s = format.signals[i];
    std::string how;
    if (s.brake_pressure) how = ", brake pressure, " + gainText(s.gain, s.gain_origin);
    if (s.engine_torque) how = ", engine torque";
    if (s.radius_from_bike) {
      std::snprintf(line, sizeof line, ", radius %.4g m from the bike file", s.radius);
      how += line;
    }
    std::snprintf(line, sizeof line, "%-10s %s [%s%s]: %ld values, %ld samples missing\n",
                  s.signal.c_str(), s.column.c_str(), s.unit.c_str(), how.c_str(),
                  report.samples[i], report.missing[i]);
    std::cout << line;
  }
  const motomu::EngineDrive& d = format.drive;
  if (d.used) {
    std::string ratios;
    for (double r : d.overall_ratios) {
      std::snprintf(line, sizeof line, "%s%.4g", ratios.empty() ? "" : " ", r);
      ratios += line;
    }
    std::snprintf(line, sizeof line, "drive      T2 = %.4g x i_g x engine torque, i_g = %s\n",
                  d.efficiency, ratios.c_str());
    std::cout << line;
    if (d.gear.column.empty()) {
      std::snprintf(line, sizeof line,
                    "gear       inferred from %s [%s] / omega2 (tolerance %.3g, wheel >= %.3g "
                    "rad/s)\n",
                    d.engine_speed.column.c_str(), d.engine_speed.unit.c_str(), d.tolerance,
                    d.min_wheel_speed);
    } else {
      std::snprintf(line, sizeof line, "gear       from %s\n", d.gear.column.c_str());
    }
    std::cout << line;
    std::string per_gear;
    for (std::size_t g = 0; g < report.gear_samples.size(); ++g) {
      std::snprintf(line, sizeof line, "%s%zu: %ld", per_gear.empty() ? "" : ", ", g + 1,
                    report.gear_samples[g]);
      per_gear += line;
    }
    std::cout << "gears      samples per gear " << per_gear << "\n";
    std::snprintf(line, sizeof line,
                  "flagged    T2 missing (no engaged gear known): clutch open %ld, neutral %ld, "
                  "wheel too slow %ld, no ratio fits %ld\n",
                  report.clutch_open, report.neutral, report.slow, report.no_gear_fits);
    std::cout << line;
  }
  if (!format.rear_brake.column.empty()) {
    std::cout << "rear brake T2 -= " << format.rear_brake.column << " [" << format.rear_brake.unit
              << "], " << gainText(format.rear_brake_gain, format.rear_brake_gain_origin) << "\n";
  }
  for (const std::string& a : format.assumptions) std::cout << "assumption " << a << "\n";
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
