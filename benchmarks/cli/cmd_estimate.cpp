/// @file cmd_estimate.cpp
/// `motomu estimate --log LOG.csv [--estimator NAME | --config FILE] [--bike BIKE.yaml]
/// [--front-tyre F.tir] [--rear-tyre R.tir] --out EST.csv`: replays a measurement log (columns
/// t,T1,T2,ax,omega1,omega2; truth and extra columns ignored) through one estimator and writes
/// one row per sample:
///   t,mu_max,mu_sigma,vx,omega1,omega2,status,update_us
/// and, for an estimator that estimates the slip stiffness scale(s) (slip_stiffness: {mode:
/// estimate}), the trailing columns k,k_sigma,k_learned (one scale for both tyres) or
/// k1,k2,k1_sigma,k2_sigma,k_learned (per tyre; k_learned 1 when every k's std is at or below
/// the option learned_sigma).
/// (%.17g, status a short word: ok, gated, hold, missing, failed, timeout; update_us the wall
/// time of that update in microseconds). `--estimator NAME` loads
/// benchmarks/estimators/NAME.yaml; without --estimator and --config the shipped default
/// (kDefaultEstimator). `--bike`, `--front-tyre`, `--rear-tyre` replace the bike and
/// tyre files of the config's model (each alone too: a tyre without --bike is the config's
/// bike on that tyre; a simplified_mf_file model is then fitted at construction,
/// docs/identification.md). Before the replay it prints the model(s) the estimator uses (bike,
/// tyres, simplified MF) to stderr, one `motomu estimate: model: ...` line each. Prints a short
/// summary: samples, final mu_max, status counts, update time mean/p99/max and the real-time
/// factor.
/// `--format DESCRIPTION.yaml` reads a logger CSV as the description says (docs/log_import.md)
/// instead of the canonical columns.
/// Exit codes: 0 ok, 2 bad input (missing column, bad config, a missing or bad bike or tyre
/// file: the message names file, line and key).
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "common_options.hpp"
#include "motomu/core/error.hpp"
#include "motomu/core/output_file.hpp"
#include "motomu/core/output_guard.hpp"
#include "motomu/estimation/estimator.hpp"
#include "motomu/estimators/registry.hpp"
#include "motomu/harness/replay.hpp"
#include "motomu/log/log.hpp"
#include "motomu/log/log_format.hpp"

namespace {

struct Options : motomu::cli::ModelFileArgs {
  std::string log;
  std::string estimator;
  std::string config;
  std::string out;
  std::string format;
  bool quiet = false;
};

constexpr int kStatusCount = 6;
const motomu::EstimateStatus kStatuses[kStatusCount] = {
    motomu::EstimateStatus::kOk,     motomu::EstimateStatus::kGated,
    motomu::EstimateStatus::kHold,   motomu::EstimateStatus::kMissing,
    motomu::EstimateStatus::kFailed, motomu::EstimateStatus::kTimeout};

int run(const Options& o) {
  motomu::cli::checkModelFiles(o);
  const std::string config_path = motomu::harness::estimatorConfigFor(o.estimator, o.config);
  motomu::checkOutputPaths({{o.log, "--log"},
                            {config_path, "--config"},
                            {o.format, "--format"},
                            {o.bike, "--bike"},
                            {o.front_tyre, "--front-tyre"},
                            {o.rear_tyre, "--rear-tyre"}},
                           {{o.out, "--out"}});
  const motomu::MeasurementLog log =
      o.format.empty() ? motomu::readLogCsv(o.log)
                       : motomu::importLog(o.log, motomu::LogFormat::fromYamlFile(o.format));
  motomu::harness::LoadedEstimator loaded =
      motomu::harness::loadEstimator(config_path, {o.bike, o.front_tyre, o.rear_tyre});
  motomu::Estimator* estimator = loaded.estimator.get();
  if (!o.quiet) {
    for (const motomu::EstimatorModel& m : loaded.models) {
      std::cerr << "motomu estimate: model: " << m.describe() << "\n";
    }
  }
  const std::string& display_name = loaded.name;

  // Written to a temporary name and renamed when complete: an interrupted run leaves no
  // truncated file that looks like a result.
  motomu::OutputFile out_file(o.out, "--out");
  std::FILE* out = out_file.stream();
  // The header follows the first estimate: it tells whether stiffness and accelerometer
  // offset columns follow.
  int stiffness_columns = -1;
  bool offset_columns = false;
  // The sensor and road errors beyond the offset, each NAME,NAME_sigma when estimated.
  using Error = motomu::Estimate::ErrorEstimate motomu::Estimate::*;
  const std::pair<const char*, Error> kErrors[] = {
      {"grade", &motomu::Estimate::grade},
      {"radius_scale", &motomu::Estimate::radius_scale},
      {"torque_scale1", &motomu::Estimate::torque_scale_front},
      {"torque_scale2", &motomu::Estimate::torque_scale_rear}};
  std::vector<Error> error_columns;
  const auto header = [&](const motomu::Estimate& first) {
    stiffness_columns = first.stiffness_count;
    offset_columns = first.ax_offset_estimated;
    std::string errors;
    for (const auto& [name, member] : kErrors) {
      if (!(first.*member).estimated) continue;
      error_columns.push_back(member);
      errors += std::string(",") + name + "," + name + "_sigma";
    }
    std::fprintf(out, "t,mu_max,mu_sigma,vx,omega1,omega2,status,update_us%s%s%s\n",
                 stiffness_columns == 1   ? ",k,k_sigma,k_learned"
                 : stiffness_columns == 2 ? ",k1,k2,k1_sigma,k2_sigma,k_learned"
                                          : "",
                 offset_columns ? ",ax_offset,ax_offset_sigma" : "", errors.c_str());
  };

  std::array<long, kStatusCount> counts{};
  std::vector<double> update_us;
  update_us.reserve(log.samples.size());
  motomu::Estimate last;
  // A fused estimator replays the log's road-condition columns (docs/fusion.md).
  motomu::harness::requireRoadConditions(*estimator, log, o.log);
  motomu::harness::replayLog(*estimator, log, [&](std::size_t, const motomu::Estimate& e) {
    last = e;
    if (stiffness_columns < 0) header(last);
    std::fprintf(out, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%s,%.3f", last.t, last.mu_max,
                 last.mu_sigma, last.vx, last.omega1, last.omega2, motomu::toString(last.status),
                 last.update_us);
    if (stiffness_columns == 1) {
      std::fprintf(out, ",%.17g,%.17g,%d", last.stiffness[0], last.stiffness_sigma[0],
                   last.stiffness_learned ? 1 : 0);
    } else if (stiffness_columns == 2) {
      std::fprintf(out, ",%.17g,%.17g,%.17g,%.17g,%d", last.stiffness[0], last.stiffness[1],
                   last.stiffness_sigma[0], last.stiffness_sigma[1],
                   last.stiffness_learned ? 1 : 0);
    }
    if (offset_columns) std::fprintf(out, ",%.17g,%.17g", last.ax_offset, last.ax_offset_sigma);
    for (const Error member : error_columns) {
      std::fprintf(out, ",%.17g,%.17g", (last.*member).value, (last.*member).sigma);
    }
    std::fputc('\n', out);
    for (int i = 0; i < kStatusCount; ++i) counts[i] += last.status == kStatuses[i];
    update_us.push_back(last.update_us);
  });
  if (stiffness_columns < 0) header(motomu::Estimate{});
  out_file.commit();  // every write checked; the reason named if one failed
  if (o.quiet) return 0;

  const size_t n = update_us.size();
  std::cout << "estimator  " << display_name << " (type " << estimator->name() << ", "
            << config_path << ")\n";
  std::cout << "log        " << o.log << ": " << n << " samples";
  if (n > 0) {
    std::cout << ", t = " << log.samples.front().t << " .. " << log.samples.back().t << " s";
  }
  std::cout << "\n";
  if (n == 0) {
    std::cout << "estimates  " << o.out << " (header only)\n";
    return 0;
  }
  char line[256];
  std::snprintf(line, sizeof line, "final      mu_max = %.4f +- %.4f (%s)\n", last.mu_max,
                last.mu_sigma, motomu::toString(last.status));
  std::cout << line;
  for (int i = 0; i < last.stiffness_count; ++i) {
    std::snprintf(line, sizeof line, "final      k%s = %.4f +- %.4f%s\n",
                  last.stiffness_count == 1 ? "" : (i == 0 ? "1" : "2"), last.stiffness[i],
                  last.stiffness_sigma[i],
                  i + 1 == last.stiffness_count
                      ? (last.stiffness_learned ? " (learned)"
                                                : " (not learned: the slip did not "
                                                  "visit the linear region enough)")
                      : "");
    std::cout << line;
  }
  if (last.ax_offset_estimated) {
    std::snprintf(line, sizeof line, "final      a_x offset = %.4f +- %.4f m/s^2\n", last.ax_offset,
                  last.ax_offset_sigma);
    std::cout << line;
  }
  for (const auto& [name, member] : kErrors) {
    if (!(last.*member).estimated) continue;
    std::snprintf(line, sizeof line, "final      %s = %.4f +- %.4f%s\n", name, (last.*member).value,
                  (last.*member).sigma, member == &motomu::Estimate::grade ? " m/s^2" : "");
    std::cout << line;
  }
  std::cout << "status    ";
  for (int i = 0; i < kStatusCount; ++i) {
    std::cout << " " << motomu::toString(kStatuses[i]) << " " << counts[i];
  }
  std::cout << "\n";
  double sum = 0.0;
  for (double u : update_us) sum += u;
  std::vector<double> sorted = update_us;
  std::sort(sorted.begin(), sorted.end());
  const double p99 = sorted[std::min(n - 1, static_cast<size_t>(0.99 * static_cast<double>(n)))];
  const double span = n > 1 ? log.samples.back().t - log.samples.front().t : 0.0;
  std::snprintf(line, sizeof line,
                "update_us  mean %.3f  median %.3f  p99 %.3f  max %.3f  (total %.3f s",
                sum / static_cast<double>(n), sorted[n / 2], p99, sorted.back(), sum * 1e-6);
  std::cout << line;
  if (span > 0.0 && sum > 0.0) {
    std::snprintf(line, sizeof line, ", real-time factor %.0f", span / (sum * 1e-6));
    std::cout << line;
  }
  std::cout << ")\n";
  std::cout << "estimates  " << o.out << " (" << n << " rows)\n";
  return 0;
}

motomu::cli::CommandRegistrar reg(30, [](CLI::App& app) {
  auto* sub = app.add_subcommand(
      "estimate", "Replay a measurement log through one estimator and write the estimates CSV");
  auto opts = std::make_shared<Options>();
  sub->add_option("--log,-l", opts->log,
                  "measurement log CSV: t [s], T1 front and T2 rear wheel torque [N m, < 0 "
                  "braking], ax [m/s^2], omega1, omega2 wheel speeds [rad/s] (truth and extra "
                  "columns ignored)")
      ->required();
  std::string names;
  for (const std::string& n : motomu::shippedEstimatorNames()) {
    names += (names.empty() ? "" : ", ") + n;
  }
  auto* name = sub->add_option("--estimator,-e", opts->estimator,
                               std::string("shipped estimator by name (benchmarks/estimators/"
                                           "NAME.yaml; default ") +
                                   motomu::kDefaultEstimator + "): " + names +
                                   " (`motomu estimators` describes them)");
  auto* config = sub->add_option("--config,-c", opts->config, "estimator config YAML file");
  name->excludes(config);
  config->excludes(name);
  sub->add_option("--out,-o", opts->out, "estimates CSV to write")->required();
  sub->add_option("--format,-f", opts->format,
                  "log description YAML: read --log as a logger CSV (docs/log_import.md)");
  motomu::cli::addModelFileOptions(sub, opts.get(), "the estimator");
  sub->add_flag("--quiet,-q", opts->quiet, "no model line, no summary");
  return std::function<int()>([opts] { return run(*opts); });
});

}  // namespace
