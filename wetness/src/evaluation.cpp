/// @file evaluation.cpp
/// Suites of simulated runs: training and held-out scoring.
#include "motomu/wetness/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/core/statistics.hpp"

namespace motomu::wetness {

WetnessSuite WetnessSuite::fromYamlFile(const std::string& path) {
  const ConfigMap map(loadYamlFile(path), path);
  WetnessSuite s;
  s.path = path;
  s.name = map.string("name", std::filesystem::path(path).stem().string());
  try {
    s.mount = mountFromString(map.string("mount", "fender"));
  } catch (const std::invalid_argument& e) {
    map.fail("mount", e.what());
  }
  for (double v : map.numberList("seeds")) {
    if (v < 0 || v != std::floor(v)) map.fail("seeds", "expected non-negative integers");
    s.seeds.push_back(static_cast<std::uint64_t>(v));
  }
  s.speeds_kmh = map.numberList("speeds_kmh");
  for (double v : s.speeds_kmh)
    if (!(v > 0 && v <= 360)) map.fail("speeds_kmh", "expected speeds in (0, 360] km/h");
  for (double g : map.numberList("gears")) {
    if (g < 1 || g != std::floor(g)) map.fail("gears", "expected gears >= 1");
    s.gears.push_back(static_cast<int>(g));
  }
  s.segment_s = map.requiredNumber("segment_s", 0.05, 1e4);
  s.water_mm = map.numberList("water_mm");
  for (double h : s.water_mm)
    if (!(h >= 0 && h <= 50)) map.fail("water_mm", "expected heights in [0, 50] mm");
  s.sample_rate_hz = map.number("sample_rate_hz", s.sample_rate_hz, 1000, 1e6);
  if (map.has("window_lengths_s")) {
    s.window_lengths_s = map.numberList("window_lengths_s");
    for (double w : s.window_lengths_s)
      if (!(w > 0 && w < 60)) map.fail("window_lengths_s", "expected lengths in (0, 60) s");
  }
  s.hold_s = map.number("hold_s", s.hold_s, 0, 60);
  s.settle_s = map.number("settle_s", s.settle_s, 0, 60);
  const std::string data = shippedDataDir() + "/data/wetness/";
  const std::string sensor = map.path("sensor", data + "sensor.yaml");
  const std::string power = map.path("powertrain", data + "sport_tourer_powertrain.yaml");
  map.finish();
  if (s.seeds.empty() || s.speeds_kmh.empty() || s.gears.empty() || s.water_mm.empty())
    map.fail("seeds", "expected non-empty seeds, speeds_kmh, gears and water_mm");
  s.sensor = loadSensorParameters(sensor);
  s.powertrain = loadPowertrain(power);
  for (int g : s.gears)
    if (g > static_cast<int>(s.powertrain.gear_ratios.size()))
      map.fail("gears", "gear " + std::to_string(g) + " beyond the powertrain's " +
                            std::to_string(s.powertrain.gear_ratios.size()) + " gears");
  return s;
}

Track WetnessSuite::track(double speed_kmh, int gear) const {
  Track t;
  t.name = name;
  t.sample_rate_hz = sample_rate_hz;
  for (double h : water_mm)
    t.segments.push_back({segment_s, h, speed_kmh / 3.6, speed_kmh / 3.6, gear});
  return t;
}

std::uint64_t WetnessSuite::runSeed(std::uint64_t seed, double speed_kmh, int gear) {
  std::uint64_t h = seed * 0x9E3779B97F4A7C15ULL;
  h ^= static_cast<std::uint64_t>(std::llround(speed_kmh * 10)) + 0x7F4A7C15ULL + (h << 6) +
       (h >> 2);
  h ^= static_cast<std::uint64_t>(gear) + 0x9E3779B9ULL + (h << 6) + (h >> 2);
  return h;
}

namespace {
bool feasible(const WetnessSuite& s, double kmh, int gear) {
  const double rpm = s.powertrain.engineRpm(kmh / 3.6, gear);
  return rpm >= s.powertrain.engine.idle_rpm && rpm <= s.powertrain.engine.max_rpm;
}
constexpr std::size_t kBlock = 4096;
}  // namespace

WetnessModel trainOnSuite(const WetnessSuite& suite, const WetnessTrainer::Options& options) {
  WetnessTrainer trainer(options);
  std::vector<double> buf(kBlock);
  std::size_t runs = 0;
  for (std::uint64_t seed : suite.seeds)
    for (double kmh : suite.speeds_kmh)
      for (int gear : suite.gears) {
        if (!feasible(suite, kmh, gear)) continue;
        const Track track = suite.track(kmh, gear);
        SignalSimulator sim(track, suite.sensor, suite.powertrain, suite.mount,
                            WetnessSuite::runSeed(seed, kmh, gear));
        trainer.beginRun(track.sample_rate_hz, std::to_string(seed) + "/" + std::to_string(kmh) +
                                                   "/" + std::to_string(gear));
        // blocks never straddle a segment boundary, so each block has one label
        const auto seg_samples =
            static_cast<std::size_t>(std::llround(suite.segment_s * track.sample_rate_hz));
        std::size_t done = 0;
        while (true) {
          const std::size_t in_seg = seg_samples - done % seg_samples;
          const std::size_t n = sim.generate(buf.data(), std::min(kBlock, in_seg));
          if (n == 0) break;
          const auto st = track.stateAt(static_cast<double>(done) / track.sample_rate_hz);
          trainer.push(buf.data(), n, st.speed_mps, st.water_mm);
          done += n;
        }
        ++runs;
      }
  if (runs == 0) throw std::invalid_argument("suite '" + suite.name + "': no feasible run");
  WetnessModel m = trainer.fit(toString(suite.mount));
  m.provenance = "suite " + suite.name + ": " + m.provenance;
  return m;
}

double EvaluationResult::binaryAccuracy() const {
  return binary_windows ? static_cast<double>(binary_correct) / binary_windows : 0.0;
}
double EvaluationResult::allWindowBinaryAccuracy() const {
  return all_binary_windows ? static_cast<double>(all_binary_correct) / all_binary_windows : 0.0;
}
double EvaluationResult::classAccuracy() const {
  std::size_t n = 0, ok = 0;
  for (std::size_t r = 0; r < kRoadClasses; ++r)
    for (std::size_t c = 0; c <= kRoadClasses; ++c) {
      n += confusion[r][c];
      if (r == c) ok += confusion[r][c];
    }
  return n ? static_cast<double>(ok) / n : 0.0;
}

EvaluationResult evaluateOnSuite(const WetnessSuite& suite, const WetnessModel& model) {
  EvaluationResult res;
  std::vector<double> windows{model.analysis.window_s};
  for (double w : suite.window_lengths_s)
    if (std::abs(w - model.analysis.window_s) > 1e-9) windows.push_back(w);
  std::vector<double> buf(kBlock);
  const std::size_t nw = windows.size();
  std::vector<WetnessModel> models(nw, model);
  for (std::size_t wi = 0; wi < nw; ++wi) {
    models[wi].analysis.window_s = windows[wi];
    models[wi].analysis.hop_s = std::min(model.analysis.hop_s, windows[wi]);
  }
  std::vector<std::vector<double>> delay_up(nw), delay_down(nw);
  std::size_t up_n = 0, down_n = 0;
  std::vector<std::vector<WetnessEstimate>> est(nw);
  for (std::uint64_t seed : suite.seeds)
    for (double kmh : suite.speeds_kmh)
      for (int gear : suite.gears) {
        if (!feasible(suite, kmh, gear)) {
          ++res.skipped_runs;
          continue;
        }
        // one simulation per run, analysed at every window length
        const Track track = suite.track(kmh, gear);
        SignalSimulator sim(track, suite.sensor, suite.powertrain, suite.mount,
                            WetnessSuite::runSeed(seed, kmh, gear));
        std::vector<std::unique_ptr<StreamingClassifier>> clf;
        for (std::size_t wi = 0; wi < nw; ++wi) {
          clf.push_back(std::make_unique<StreamingClassifier>(models[wi], track.sample_rate_hz));
          est[wi].clear();
        }
        std::size_t n;
        while ((n = sim.generate(buf.data(), kBlock)) > 0)
          for (std::size_t wi = 0; wi < nw; ++wi) clf[wi]->push(buf.data(), n, kmh / 3.6, est[wi]);
        ++res.runs;
        // scores at the model's own window length
        const double w = clf[0]->windowSeconds();
        ConditionScore cs{kmh, gear};
        for (const auto& e : est[0]) {
          const auto st = track.stateAt(e.t - 1e-9);
          const auto st0 = track.stateAt(e.t - w + 1e-9);
          if (st.segment != st0.segment) continue;  // a water change inside the window
          const RoadClass truth = classOfWaterHeight(st.water_mm);
          const bool binary = truth == RoadClass::kDry || st.water_mm >= 0.2;
          const bool said_wet = hasClass(e.status) && e.road_class != RoadClass::kDry;
          const bool ok = hasClass(e.status) && said_wet == (truth != RoadClass::kDry);
          if (binary) ++res.all_binary_windows, res.all_binary_correct += ok;
          double seg_start = 0;
          for (std::size_t k = 0; k < st.segment; ++k) seg_start += track.segments[k].duration_s;
          const bool transient = st.segment > 0 && e.t - w < seg_start + suite.settle_s - 1e-9;
          if (transient) continue;
          const std::size_t col =
              hasClass(e.status) ? static_cast<std::size_t>(e.road_class) : kRoadClasses;
          ++res.confusion[static_cast<std::size_t>(truth)][col];
          if (!hasClass(e.status)) ++res.flagged_windows;
          if (binary) {
            ++cs.windows, ++res.binary_windows;
            cs.correct += ok, res.binary_correct += ok;
          }
        }
        res.conditions.push_back(cs);
        // detection delays at each dry -> wet (>= 0.2 mm) and wet -> dry change
        double t0 = 0;
        for (std::size_t k = 0; k + 1 < track.segments.size(); ++k) {
          t0 += track.segments[k].duration_s;
          const double before = track.segments[k].water_mm, after = track.segments[k + 1].water_mm;
          const bool up = before == 0 && after >= 0.2, down = before >= 0.2 && after == 0;
          if (!up && !down) continue;
          (up ? up_n : down_n)++;
          const double t_end = t0 + track.segments[k + 1].duration_s;
          for (std::size_t wi = 0; wi < nw; ++wi) {
            double found = -1, start = -1;
            for (const auto& e : est[wi]) {
              if (e.t < t0 || e.t > t_end + 1e-9) continue;
              const bool now = hasClass(e.status) && (up ? e.road_class != RoadClass::kDry
                                                         : e.road_class == RoadClass::kDry);
              if (!now) {
                start = -1;
                continue;
              }
              if (start < 0) start = e.t;
              if (e.t - start >= suite.hold_s - 1e-9) {
                found = start - t0;
                break;
              }
            }
            if (found >= 0) (up ? delay_up : delay_down)[wi].push_back(found);
          }
        }
      }
  for (std::size_t wi = 0; wi < nw; ++wi)
    for (int dir = 0; dir < 2; ++dir) {
      const auto& d = dir == 0 ? delay_up[wi] : delay_down[wi];
      DelayScore sc;
      sc.window_s = windows[wi];
      sc.direction = dir == 0 ? "dry->wet" : "wet->dry";
      sc.transitions = dir == 0 ? up_n : down_n;
      sc.detected = d.size();
      sc.median_s = median(d).value_or(0.0);
      sc.p90_s = quantile(d, 0.9).value_or(0.0);
      sc.max_s = maxOf(d).value_or(0.0);
      res.delays.push_back(sc);
    }
  return res;
}

}  // namespace motomu::wetness
