/// @file cmd_wetness.cpp
/// `motomu wetness`: the piezo wetness sensor (docs/wetness.md).
///
///   motomu wetness simulate ROAD.yaml --out SIGNAL.wav|.csv [--truth TRUTH.csv] [--seed N]
///       [--mount fender|engine]          TRUTH.csv `t,water_height_mm,speed,gear` (s, mm, m/s)
///   motomu wetness psd SIGNAL --out PSD.csv [--segment N] [--overlap F] [--window hann]
///       [--detrend constant|none] [--from T] [--to T]    PSD.csv `f_hz,psd` (V^2/Hz, one-sided)
///   motomu wetness train RUN... --out MODEL.yaml   (RUN = SIGNAL[,TRUTH]; TRUTH defaults to
///       SIGNAL's name with .truth.csv)   or   motomu wetness train --suite SUITE.yaml --out ...
///   motomu wetness classify SIGNAL --model MODEL.yaml --out WET.csv (--speed M/S |
///       --speed-log CSV)   WET.csv `t,band_power_db,class,water_height_mm,confidence,status,water_probability`
///   motomu wetness evaluate SUITE.yaml --model MODEL.yaml [--out DIR] [--mount ...]
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "command.hpp"
#include "motomu/core/error.hpp"
#include "motomu/core/output_file.hpp"
#include "motomu/core/output_guard.hpp"
#include "motomu/tyre/tyre.hpp"
#include "motomu/wetness/classifier.hpp"
#include "motomu/wetness/evaluation.hpp"
#include "motomu/wetness/signal_io.hpp"
#include "motomu/wetness/signal_model.hpp"
#include "motomu/wetness/spectrum.hpp"

namespace {

namespace mw = motomu::wetness;
const char* kCommandLine = "command line";
constexpr std::size_t kBlock = 8192;

struct Options {
  // simulate
  std::string road, out, truth, mount;
  std::int64_t seed = 1;
  // psd
  std::string signal;
  std::size_t segment = 512;
  double overlap = 0.5;
  std::string window = "hann", detrend = "constant";
  double from = 0, to = -1;
  double volts_per_unit = 1.0;
  // train / classify / evaluate
  std::vector<std::string> runs;
  std::string suite, model, speed_log, on_bad = "flag";
  std::string speed;  ///< --speed as written (parsed and range-checked in runClassify)
  double window_s = 0.1, hop_s = 0.025, speed_ref = 22.22;
  std::vector<double> band;
};

std::string sidecarTruth(const std::string& signal) {
  std::filesystem::path p(signal);
  return (p.parent_path() / (p.stem().string() + ".truth.csv")).string();
}

/// An option's value inside [lo, hi] (NaN and infinities are outside), else InputError naming it.
void requireRange(double v, double lo, double hi, const char* key, const char* what) {
  if (v >= lo && v <= hi) return;
  std::ostringstream m;
  m << "expected " << what << " in [" << lo << ", " << hi << "], got " << v;
  throw motomu::InputError(kCommandLine, 0, key, m.str());
}

mw::Mount parseMount(const std::string& s, mw::Mount fallback) {
  if (s.empty()) return fallback;
  try {
    return mw::mountFromString(s);
  } catch (const std::invalid_argument& e) {
    throw motomu::InputError(kCommandLine, 0, "--mount", e.what());
  }
}

int runSimulate(const Options& o) {
  const std::string truth = o.truth.empty() ? sidecarTruth(o.out) : o.truth;
  motomu::checkOutputPaths(
      {{o.road, "ROAD"}},
      {{o.out, "--out"},
       {truth, o.truth.empty() ? "--truth (default: OUT.truth.csv)" : "--truth"}});
  const mw::TrackFile tf = mw::loadTrackFile(o.road);
  const mw::Mount mount = parseMount(o.mount, mw::Mount::kFender);
  mw::signalFormatFromPath(o.out);
  {
    // The outputs' size from the track (4 bytes per WAV sample, ~26 per CSV row, ~30 per truth
    // row), refused before anything is written when the file system cannot take it.
    const double samples = tf.track.duration() * tf.track.sample_rate_hz;
    const bool wav = mw::signalFormatFromPath(o.out) == mw::SignalFormat::kWavFloat;
    const double bytes =
        samples * (wav ? 4.0 : 26.0) + tf.track.duration() * tf.track.truth_rate_hz * 30.0;
    struct statvfs fsinfo {};
    const std::filesystem::path parent = std::filesystem::absolute(o.out).parent_path();
    if (::statvfs(parent.c_str(), &fsinfo) == 0) {
      const double free_bytes = static_cast<double>(fsinfo.f_bavail) * fsinfo.f_frsize;
      if (bytes > free_bytes)
        throw motomu::InputError(kCommandLine, 0, "--out",
                                 "the signal and truth need about " + std::to_string(bytes / 1e6) +
                                     " MB, the file system of '" + parent.string() + "' has " +
                                     std::to_string(free_bytes / 1e6) + " MB free");
    }
  }
  mw::SignalSimulator sim(tf.track, tf.sensor, tf.powertrain, mount,
                          static_cast<std::uint64_t>(o.seed));
  // The truth is written first into its temporary and renamed after the signal: both files or
  // neither.
  motomu::OutputFile truth_file(truth, "--truth");
  FILE* f = truth_file.stream();
  std::fprintf(f, "t,water_height_mm,speed,gear\n");
  const double dur = tf.track.duration();
  const auto rows = static_cast<long>(std::floor(dur * tf.track.truth_rate_hz + 1e-9));
  for (long k = 0; k <= rows; ++k) {
    const double t = k / tf.track.truth_rate_hz;
    const auto st = tf.track.stateAt(std::min(t, dur));
    std::fprintf(f, "%.6f,%.6g,%.6g,%d\n", t, st.water_mm, st.speed_mps, st.gear);
  }
  if (std::fflush(f) != 0 || std::ferror(f)) truth_file.commit();  // throws, naming the reason
  mw::SignalWriter w(o.out, tf.track.sample_rate_hz);
  std::vector<double> buf(kBlock);
  std::size_t n;
  while ((n = sim.generate(buf.data(), buf.size())) > 0) w.write(buf.data(), n);
  w.close();
  try {
    truth_file.commit();
  } catch (const motomu::InputError&) {
    std::remove(o.out.c_str());  // no signal without its truth
    throw;
  }
  std::fprintf(stderr, "wetness simulate: %s, %s, %.3f s at %.0f Hz -> %s, %s\n",
               tf.track.name.c_str(), mw::toString(mount), dur, tf.track.sample_rate_hz,
               o.out.c_str(), truth.c_str());
  return 0;
}

/// Half of the physical memory, bytes (as a scenario's budget, docs/plant.md).
double memoryBudgetBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return 0.5 * (pages > 0 && page > 0 ? static_cast<double>(pages) * page : 4e9);
}

int runPsd(const Options& o) {
  motomu::checkOutputPaths({{o.signal, "SIGNAL"}}, {{o.out, "--out"}});
  mw::SignalReader r(o.signal, o.volts_per_unit);
  mw::SegmentOptions so;
  so.segment = o.segment;
  so.overlap = o.overlap;
  try {
    so.window = mw::windowFromString(o.window);
    so.validate();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    const std::string key = what.rfind("segment", 0) == 0   ? "--segment"
                            : what.rfind("overlap", 0) == 0 ? "--overlap"
                                                            : "--window";
    throw motomu::InputError(kCommandLine, 0, key, what);
  }
  if (o.detrend != "constant" && o.detrend != "none")
    throw motomu::InputError(kCommandLine, 0, "--detrend", "expected constant or none");
  so.detrend = o.detrend == "none" ? mw::Detrend::kNone : mw::Detrend::kConstant;
  const double fs = r.sampleRate();
  if (!(std::isfinite(o.from) && o.from >= 0 && o.from < 1e9))
    throw motomu::InputError(kCommandLine, 0, "--from", "expected a start time in [0, 1e9) s");
  if (o.to != -1 && !(std::isfinite(o.to) && o.to > o.from && o.to < 1e9))
    throw motomu::InputError(kCommandLine, 0, "--to", "expected an end time after --from, < 1e9 s");
  const auto first = static_cast<std::size_t>(std::llround(o.from * fs));
  const std::size_t last =
      o.to > 0 ? static_cast<std::size_t>(std::llround(o.to * fs)) : static_cast<std::size_t>(-1);
  // The segment is bounded before anything is allocated: by the samples in the range and by
  // the memory its buffers take.
  const std::size_t available =
      std::min(last, r.sampleCountBound()) - std::min(first, r.sampleCountBound());
  if (o.segment > available)
    throw motomu::InputError(kCommandLine, 0, "--segment",
                             "expected at most the " + std::to_string(available) +
                                 " samples of the signal in the range, got " +
                                 std::to_string(o.segment));
  if (static_cast<double>(so.estimatedBytes()) > memoryBudgetBytes())
    throw motomu::InputError(kCommandLine, 0, "--segment",
                             "a segment of " + std::to_string(o.segment) + " samples needs " +
                                 std::to_string(so.estimatedBytes() / 1000000) +
                                 " MB, more than half of the physical memory");
  mw::WelchPsd psd(so, r.sampleRate());
  std::vector<double> buf(kBlock);
  std::size_t pos = 0, n;
  while (pos < last && (n = r.read(buf.data(), buf.size())) > 0) {
    std::size_t b = pos < first ? std::min(n, first - pos) : 0;
    std::size_t e = std::min(n, last - pos);
    if (b < e) psd.push(buf.data() + b, e - b);
    pos += n;
  }
  if (psd.segments() == 0)
    throw motomu::InputError(o.signal, 0, "",
                             "expected at least one complete segment of " +
                                 std::to_string(o.segment) + " finite samples in the range");
  const auto f = psd.frequencies();
  const auto d = psd.density();
  for (std::size_t k = 0; k < d.size(); ++k)
    if (!std::isfinite(d[k]) || !std::isfinite(f[k]))
      throw motomu::InputError(o.signal, 0, "--volts-per-unit",
                               "the spectrum is not finite at " + std::to_string(f[k]) +
                                   " Hz: expected samples whose squares stay finite");
  motomu::OutputFile out_file(o.out, "--out");
  FILE* out = out_file.stream();
  std::fprintf(out, "f_hz,psd\n");
  for (std::size_t k = 0; k < f.size(); ++k) std::fprintf(out, "%.10g,%.10g\n", f[k], d[k]);
  out_file.commit();
  std::fprintf(stderr, "wetness psd: %zu segments (%zu skipped as non-finite), fs %.6g Hz\n",
               psd.segments(), psd.skippedSegments(), fs);
  return 0;
}

mw::WetnessTrainer::Options trainerOptions(const Options& o) {
  mw::WetnessTrainer::Options t;
  requireRange(o.window_s, 1e-4, 100, "--window-s", "an analysis window (s)");
  requireRange(o.hop_s, 1e-5, 100, "--hop-s", "a hop (s)");
  requireRange(o.speed_ref, 0.1, 100, "--speed-ref", "a reference speed (m/s)");
  t.analysis.window_s = o.window_s;
  t.analysis.hop_s = o.hop_s;
  t.speed_ref_mps = o.speed_ref;
  if (!o.band.empty()) {
    if (o.band.size() != 2 || !(o.band[1] > o.band[0] && o.band[0] >= 0 && o.band[1] <= 1e6))
      throw motomu::InputError(kCommandLine, 0, "--band",
                               "expected LO HI in Hz with 0 <= LO < HI <= 1e6");
    t.fixed_lo_hz = o.band[0], t.fixed_hi_hz = o.band[1];
  }
  try {
    t.analysis.validate();
  } catch (const std::invalid_argument& e) {
    throw motomu::InputError(kCommandLine, 0, "--window-s/--hop-s", e.what());
  }
  return t;
}

void printModel(const mw::WetnessModel& m) {
  std::fprintf(stderr, "wetness train: band %.0f-%.0f Hz; %s\n", m.band_lo_hz, m.band_hi_hz,
               m.provenance.c_str());
  for (std::size_t c = 0; c < mw::kRoadClasses; ++c)
    std::fprintf(stderr, "  %-8s %8.2f dB %+7.2f dB/decade  sigma %.2f dB  (%zu windows)\n",
                 mw::toString(static_cast<mw::RoadClass>(c)), m.classes[c].intercept_db,
                 m.classes[c].slope_db, m.classes[c].sigma_db, m.classes[c].windows);
}

int runTrain(const Options& o) {
  std::vector<motomu::NamedPath> inputs = {{o.suite, "--suite"}};
  for (const std::string& run : o.runs) {
    const std::size_t comma = run.find(',');
    const std::string sig = run.substr(0, comma);
    inputs.push_back({sig, "RUNS signal"});
    inputs.push_back(
        {comma == std::string::npos ? sidecarTruth(sig) : run.substr(comma + 1), "RUNS truth"});
  }
  motomu::checkOutputPaths(inputs, {{o.out, "--out"}});
  const auto opts = trainerOptions(o);
  mw::WetnessModel m;
  if (!o.suite.empty()) {
    if (!o.runs.empty())
      throw motomu::InputError(kCommandLine, 0, "RUNS", "give either --suite or RUN files");
    mw::WetnessSuite s = mw::WetnessSuite::fromYamlFile(o.suite);
    s.mount = parseMount(o.mount, s.mount);
    m = mw::trainOnSuite(s, opts);
  } else {
    if (o.runs.empty())
      throw motomu::InputError(kCommandLine, 0, "RUNS",
                               "expected RUN files (SIGNAL[,TRUTH]) or --suite SUITE.yaml");
    mw::WetnessTrainer trainer(opts);
    constexpr std::size_t kLabelBlock = 250;
    std::vector<double> buf(kLabelBlock);
    for (const std::string& run : o.runs) {
      const std::size_t comma = run.find(',');
      const std::string sig = run.substr(0, comma);
      const std::string tru =
          comma == std::string::npos ? sidecarTruth(sig) : run.substr(comma + 1);
      mw::SignalReader r(sig, o.volts_per_unit);
      mw::TruthTrace truth(tru);
      try {
        trainer.beginRun(r.sampleRate(), sig);
      } catch (const std::invalid_argument& e) {
        throw motomu::InputError(sig, 0, "", e.what());
      }
      std::size_t n;
      while ((n = r.read(buf.data(), buf.size())) > 0) {
        const double t = static_cast<double>(r.position() - n) / r.sampleRate();
        const auto& row = truth.at(t);
        trainer.push(buf.data(), n, row.speed_mps, row.water_mm);
      }
    }
    try {
      m = trainer.fit(o.mount.empty() ? "unspecified" : o.mount);
    } catch (const std::invalid_argument& e) {
      throw motomu::InputError(o.runs.front(), 0, "", e.what());
    }
  }
  m.writeYamlFile(o.out);
  printModel(m);
  return 0;
}

int runClassify(const Options& o) {
  motomu::checkOutputPaths(
      {{o.signal, "SIGNAL"}, {o.model, "--model"}, {o.speed_log, "--speed-log"}},
      {{o.out, "--out"}});
  if (!o.speed.empty() && !o.speed_log.empty())
    throw motomu::InputError(kCommandLine, 0, "--speed",
                             "expected one of --speed M/S or --speed-log CSV (t,speed), not both");
  if (o.speed.empty() && o.speed_log.empty())
    throw motomu::InputError(kCommandLine, 0, "--speed",
                             "expected --speed M/S or --speed-log CSV (t,speed)");
  double speed = 0;
  if (!o.speed.empty()) {
    if (!motomu::parseDecimalNumber(o.speed, &speed))
      throw motomu::InputError(kCommandLine, 0, "--speed",
                               "expected a speed in m/s (a decimal number), got '" + o.speed + "'");
    requireRange(speed, 0, mw::kMaxSpeedMps, "--speed", "a speed (m/s)");
  }
  const mw::WetnessModel model = mw::WetnessModel::fromYamlFile(o.model);
  mw::SignalReader r(o.signal, o.volts_per_unit);
  if (o.on_bad != "flag" && o.on_bad != "error")
    throw motomu::InputError(kCommandLine, 0, "--on-bad-signal", "expected flag or error");
  mw::WetnessModel m = model;
  m.analysis.full_scale_v = r.fullScaleV();
  std::unique_ptr<mw::StreamingClassifier> clf;
  try {
    clf = std::make_unique<mw::StreamingClassifier>(m, r.sampleRate());
  } catch (const std::invalid_argument& e) {
    throw motomu::InputError(o.signal, 0, "", e.what());
  }
  std::unique_ptr<mw::SpeedTrace> trace;
  if (!o.speed_log.empty()) trace = std::make_unique<mw::SpeedTrace>(o.speed_log);
  // Written beside --out and renamed when complete: an error leaves no partial file.
  motomu::OutputFile out_file(o.out, "--out");
  FILE* out = out_file.stream();
  std::fprintf(out, "t,band_power_db,class,water_height_mm,confidence,status,water_probability\n");
  std::vector<double> buf(1024);
  std::vector<mw::WetnessEstimate> est;
  est.reserve(64);
  std::size_t n, rows = 0, flagged = 0;
  double first_flag_t = -1;
  std::string first_flag;
  // The summary: windows per class (each stands for one hop of time), the first window that
  // is not dry.
  std::size_t per_class[mw::kRoadClasses] = {0, 0, 0, 0};
  double first_wet_t = -1;
  mw::RoadClass first_wet = mw::RoadClass::kUnknown;
  while ((n = r.read(buf.data(), buf.size())) > 0) {
    const double t_mid = (static_cast<double>(r.position()) - 0.5 * n) / r.sampleRate();
    // NaN where the speed log does not cover the signal: those windows are bad_speed.
    const double v = trace ? trace->at(t_mid) : speed;
    est.clear();
    clf->push(buf.data(), n, v, est);
    for (const auto& e : est) {
      ++rows;
      if (e.status != mw::SignalStatus::kOk) {
        if (first_flag_t < 0) first_flag_t = e.t, first_flag = mw::toString(e.status);
        ++flagged;
        const bool bad = e.status == mw::SignalStatus::kNonFinite ||
                         e.status == mw::SignalStatus::kConstant ||
                         e.status == mw::SignalStatus::kClipped;
        if (bad && o.on_bad == "error") {
          throw motomu::InputError(o.signal, 0, "",
                                   "window ending at t = " + std::to_string(e.t) + " s is " +
                                       mw::toString(e.status) +
                                       ": expected a finite, varying, unclipped signal");
        }
      }
      if (std::isfinite(e.band_power_db))
        std::fprintf(out, "%.6f,%.4f,", e.t, e.band_power_db);
      else
        std::fprintf(out, "%.6f,nan,", e.t);
      if (mw::hasClass(e.status)) {
        const auto c = static_cast<std::size_t>(e.road_class);
        if (c < mw::kRoadClasses) ++per_class[c];
        if (e.road_class != mw::RoadClass::kDry && c < mw::kRoadClasses && first_wet_t < 0)
          first_wet_t = e.t, first_wet = e.road_class;
        std::fprintf(out, "%s,%.4g,%.4f,%s,%.4f\n", mw::toString(e.road_class), e.water_mm,
                     e.confidence, mw::toString(e.status), e.water_probability);
      } else
        std::fprintf(out, "unknown,nan,0,%s,0\n", mw::toString(e.status));
    }
  }
  if (rows == 0)
    throw motomu::InputError(o.signal, 0, "",
                             "expected at least one analysis window (" +
                                 std::to_string(clf->windowSeconds()) + " s) of signal");
  out_file.commit();
  // Summary: time per class (windows x hop) and the first window that is not dry.
  const double hop = m.analysis.hop_s;
  std::printf("windows    %zu (one every %.3f s), %zu without a class (status not ok)\n", rows, hop,
              flagged);
  std::printf("classes   ");
  for (std::size_t c = 0; c < mw::kRoadClasses; ++c)
    std::printf(" %s %.2f s%s", mw::toString(static_cast<mw::RoadClass>(c)),
                static_cast<double>(per_class[c]) * hop, c + 1 < mw::kRoadClasses ? "," : "\n");
  if (first_wet_t >= 0)
    std::printf("first wet  window ending at t = %.3f s (%s)\n", first_wet_t,
                mw::toString(first_wet));
  else
    std::printf("first wet  none: every classified window is dry\n");
  if (flagged)
    std::fprintf(stderr,
                 "wetness classify: warning: %zu of %zu windows flagged (first at t = %.3f s: "
                 "%s); see the status column\n",
                 flagged, rows, first_flag_t, first_flag.c_str());
  return 0;
}

const char* const kEvaluationFiles[] = {"summary.csv", "confusion.csv", "conditions.csv",
                                        "delays.csv"};

int runEvaluate(const Options& o) {
  if (!o.out.empty()) {
    std::vector<motomu::NamedPath> outputs;
    for (const char* name : kEvaluationFiles) {
      outputs.push_back(
          {(std::filesystem::path(o.out) / name).string(), std::string("--out ") + name});
    }
    motomu::checkOutputPaths({{o.suite, "SUITE"}, {o.model, "--model"}}, outputs);
    std::error_code ec;
    if (std::filesystem::exists(o.out, ec) && !std::filesystem::is_directory(o.out, ec))
      throw motomu::InputError(kCommandLine, 0, "--out",
                               "'" + o.out + "' is a file: expected a directory");
  }
  mw::WetnessSuite s = mw::WetnessSuite::fromYamlFile(o.suite);
  s.mount = parseMount(o.mount, s.mount);
  const mw::WetnessModel model = mw::WetnessModel::fromYamlFile(o.model);
  if (s.sample_rate_hz / 2 < model.band_hi_hz)
    throw motomu::InputError(s.path, 0, "sample_rate_hz",
                             "expected at least 2 x the upper band edge of the model '" + o.model +
                                 "' = " + std::to_string(2 * model.band_hi_hz) + " Hz, got " +
                                 std::to_string(s.sample_rate_hz) + " Hz");
  const mw::EvaluationResult r = mw::evaluateOnSuite(s, model);
  if (r.runs == 0)
    throw motomu::InputError(s.path, 0, "speeds_kmh",
                             "no run is feasible (" + std::to_string(r.skipped_runs) +
                                 " skipped: the engine speed of every speed and gear is outside "
                                 "the powertrain's idle..max rpm): expected at least one");
  std::printf("suite %s, mount %s, model %s\n", s.name.c_str(), mw::toString(s.mount),
              o.model.c_str());
  std::printf(
      "runs %zu (skipped %zu infeasible); steady windows: dry-vs-wet (>= 0.2 mm) "
      "accuracy %.2f %% over %zu windows, four-class accuracy %.2f %%, flagged %zu; all "
      "windows (transients included): dry-vs-wet %.2f %% over %zu\n\n",
      r.runs, r.skipped_runs, 100 * r.binaryAccuracy(), r.binary_windows, 100 * r.classAccuracy(),
      r.flagged_windows, 100 * r.allWindowBinaryAccuracy(), r.all_binary_windows);
  std::printf(
      "| truth \\ predicted | dry | damp | wet | ponding | unknown |\n|---|---|---|---|---|---|\n");
  for (std::size_t t = 0; t < mw::kRoadClasses; ++t) {
    std::printf("| %s |", mw::toString(static_cast<mw::RoadClass>(t)));
    for (std::size_t c = 0; c <= mw::kRoadClasses; ++c) std::printf(" %zu |", r.confusion[t][c]);
    std::printf("\n");
  }
  std::printf(
      "\n| window [s] | change | detected | median [s] | p90 [s] | max [s] |\n"
      "|---|---|---|---|---|---|\n");
  for (const auto& d : r.delays)
    std::printf("| %.3f | %s | %zu/%zu | %.3f | %.3f | %.3f |\n", d.window_s, d.direction.c_str(),
                d.detected, d.transitions, d.median_s, d.p90_s, d.max_s);
  if (!o.out.empty()) {
    std::filesystem::create_directories(o.out);
    const std::string dir = o.out + "/";
    // The four files or none (one commit step).
    motomu::OutputSet files;
    FILE* f = files.add(dir + "summary.csv", "--out").stream();
    std::fprintf(f,
                 "suite,mount,runs,skipped_runs,binary_windows,binary_accuracy,"
                 "class_accuracy,flagged_windows,all_binary_windows,all_binary_accuracy\n"
                 "%s,%s,%zu,%zu,%zu,%.6f,%.6f,%zu,%zu,%.6f\n",
                 s.name.c_str(), mw::toString(s.mount), r.runs, r.skipped_runs, r.binary_windows,
                 r.binaryAccuracy(), r.classAccuracy(), r.flagged_windows, r.all_binary_windows,
                 r.allWindowBinaryAccuracy());
    f = files.add(dir + "confusion.csv", "--out").stream();
    std::fprintf(f, "truth,dry,damp,wet,ponding,unknown\n");
    for (std::size_t t = 0; t < mw::kRoadClasses; ++t) {
      std::fprintf(f, "%s", mw::toString(static_cast<mw::RoadClass>(t)));
      for (std::size_t c = 0; c <= mw::kRoadClasses; ++c)
        std::fprintf(f, ",%zu", r.confusion[t][c]);
      std::fprintf(f, "\n");
    }
    f = files.add(dir + "conditions.csv", "--out").stream();
    std::fprintf(f, "speed_kmh,gear,windows,binary_accuracy\n");
    for (const auto& c : r.conditions)
      std::fprintf(f, "%g,%d,%zu,%.6f\n", c.speed_kmh, c.gear, c.windows,
                   c.windows ? static_cast<double>(c.correct) / c.windows : 0.0);
    f = files.add(dir + "delays.csv", "--out").stream();
    std::fprintf(f, "window_s,direction,transitions,detected,median_s,p90_s,max_s\n");
    for (const auto& d : r.delays)
      std::fprintf(f, "%g,%s,%zu,%zu,%.6f,%.6f,%.6f\n", d.window_s, d.direction.c_str(),
                   d.transitions, d.detected, d.median_s, d.p90_s, d.max_s);
    files.commit();
  }
  return 0;
}

motomu::cli::CommandRegistrar reg(60, [](CLI::App& app) {
  auto* sub = app.add_subcommand(
      "wetness", "Piezo wetness sensor: simulate, power spectra, train, classify, evaluate");
  sub->require_subcommand(1);
  auto o = std::make_shared<Options>();
  auto run = std::make_shared<std::function<int()>>();

  auto* sim =
      sub->add_subcommand("simulate", "Simulate the sensor voltage over a road (track YAML)");
  sim->add_option("ROAD", o->road, "track YAML (segments of water height, speed, gear)")
      ->required();
  sim->add_option("--out,-o", o->out, "signal file, .wav (32-bit float, V) or .csv (t,voltage)")
      ->required();
  sim->add_option("--truth", o->truth, "TRUTH.csv (default: OUT's name with .truth.csv)");
  sim->add_option("--seed", o->seed, "noise seed (0..2147483647)")
      ->capture_default_str()
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{2147483647}));
  sim->add_option("--mount", o->mount, "fender (default) or engine");
  sim->callback([o, run] { *run = [o] { return runSimulate(*o); }; });

  auto* psd = sub->add_subcommand("psd", "Welch power spectral density (one-sided, V^2/Hz)");
  psd->add_option("SIGNAL", o->signal, "WAV or CSV t,voltage")->required();
  psd->add_option("--out,-o", o->out, "PSD.csv with columns f_hz,psd")->required();
  psd->add_option("--segment", o->segment, "samples per segment")->capture_default_str();
  psd->add_option("--overlap", o->overlap, "overlap fraction [0, 1)")->capture_default_str();
  psd->add_option("--window", o->window, "hann, hamming or rectangular")->capture_default_str();
  psd->add_option("--detrend", o->detrend, "constant (subtract segment mean) or none")
      ->capture_default_str();
  psd->add_option("--from", o->from, "start time, s")->capture_default_str();
  psd->add_option("--to", o->to, "end time, s (default: end of file)");
  psd->add_option("--volts-per-unit", o->volts_per_unit, "scale of the samples, V per unit")
      ->capture_default_str();
  psd->callback([o, run] { *run = [o] { return runPsd(*o); }; });

  auto* tr = sub->add_subcommand("train", "Train a wetness model on labelled runs");
  tr->add_option("RUNS", o->runs,
                 "SIGNAL[,TRUTH.csv] per run (TRUTH: t,water_height_mm,speed,gear)");
  tr->add_option("--suite", o->suite, "simulate the runs of a training suite instead");
  tr->add_option("--out,-o", o->out, "MODEL.yaml")->required();
  tr->add_option("--mount", o->mount, "fender or engine (suite: overrides its mount)");
  tr->add_option("--window-s", o->window_s, "analysis window, s")->capture_default_str();
  tr->add_option("--hop-s", o->hop_s, "time between results, s")->capture_default_str();
  tr->add_option("--band", o->band, "fixed band LO HI in Hz (default: chosen by training)")
      ->expected(2);
  tr->add_option("--speed-ref", o->speed_ref, "reference speed of the class laws, m/s")
      ->capture_default_str();
  tr->add_option("--volts-per-unit", o->volts_per_unit, "scale of the samples, V per unit")
      ->capture_default_str();
  tr->callback([o, run] { *run = [o] { return runTrain(*o); }; });

  auto* cl = sub->add_subcommand("classify", "Classify road wetness per analysis window");
  cl->add_option("SIGNAL", o->signal, "WAV or CSV t,voltage")->required();
  cl->add_option("--model", o->model, "MODEL.yaml (data/wetness/fender.yaml)")->required();
  cl->add_option("--out,-o", o->out, "WET.csv")->required();
  cl->add_option("--speed", o->speed, "constant vehicle speed, m/s (0..150)");
  cl->add_option("--speed-log", o->speed_log, "CSV with columns t,speed (s, m/s), e.g. TRUTH.csv");
  cl->add_option("--on-bad-signal", o->on_bad,
                 "flag (status column, exit 0) or error (exit 2) for non-finite, constant or "
                 "clipped windows")
      ->capture_default_str();
  cl->add_option("--volts-per-unit", o->volts_per_unit, "scale of the samples, V per unit")
      ->capture_default_str();
  cl->callback([o, run] { *run = [o] { return runClassify(*o); }; });

  auto* ev = sub->add_subcommand("evaluate", "Score a model on a suite of simulated runs");
  ev->add_option("SUITE", o->suite, "suite YAML (benchmarks/wetness/*.yaml)")->required();
  ev->add_option("--model", o->model, "MODEL.yaml")->required();
  ev->add_option("--out,-o", o->out, "directory for summary/confusion/conditions/delays CSV");
  ev->add_option("--mount", o->mount, "override the suite's mount");
  ev->callback([o, run] { *run = [o] { return runEvaluate(*o); }; });

  return std::function<int()>([run] {
    if (!*run) throw motomu::InputError(kCommandLine, 0, "", "expected a wetness subcommand");
    return (*run)();
  });
});

}  // namespace
