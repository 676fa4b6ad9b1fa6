/// @file road_signal.cpp
/// Wetness signal beside a vehicle run (road_signal.hpp).
#include "motomu/simulation/road_signal.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "motomu/core/data_dir.hpp"

namespace motomu {
namespace {

/// Linear interpolation of y(x) at xq (clamped to the ends); x increasing.
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double xq) {
  if (xq <= x.front()) return y.front();
  if (xq >= x.back()) return y.back();
  const auto it = std::upper_bound(x.begin(), x.end(), xq);
  const std::size_t k = static_cast<std::size_t>(it - x.begin());
  const double a = (xq - x[k - 1]) / (x[k] - x[k - 1]);
  return y[k - 1] + a * (y[k] - y[k - 1]);
}

int chooseGear(const wetness::Powertrain& p, double v_lo, double v_hi) {
  for (int g = static_cast<int>(p.gear_ratios.size()); g >= 1; --g) {
    if (p.engineRpm(v_lo, g) >= 1.5 * p.engine.idle_rpm &&
        p.engineRpm(v_hi, g) <= 0.9 * p.engine.max_rpm) {
      return g;
    }
  }
  return 1;
}

}  // namespace

std::vector<wetness::WetnessEstimate> classifyRun(
    const SurfaceRoad& road, const std::vector<double>& t, const std::vector<double>& speed_mps,
    const wetness::WetnessModel& model, std::uint64_t seed, const RoadSignalOptions& options) {
  if (road.empty()) throw std::invalid_argument("classifyRun: the road has no segments");
  if (t.size() < 2 || t.size() != speed_mps.size()) {
    throw std::invalid_argument("classifyRun: t and speed need the same length >= 2");
  }
  if (!(options.piece_s > 0.0)) throw std::invalid_argument("classifyRun: piece_s must be > 0");
  const wetness::SensorParameters sensor = wetness::loadSensorParameters(
      options.sensor_file.empty() ? dataPath("data/wetness/sensor.yaml") : options.sensor_file);
  const wetness::Powertrain powertrain = wetness::loadPowertrain(
      options.powertrain_file.empty() ? dataPath("data/wetness/sport_tourer_powertrain.yaml")
                                      : options.powertrain_file);
  const double t0 = t.front(), t1 = t.back();
  // Piece boundaries: every piece_s and every road segment start.
  std::vector<double> cuts;
  for (double a = t0; a < t1; a += options.piece_s) cuts.push_back(a);
  for (const RoadSegment& s : road.segments()) {
    if (s.t > t0 && s.t < t1) cuts.push_back(s.t);
  }
  cuts.push_back(t1);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end(),
                         [](double a, double b) { return std::abs(a - b) < 1e-9; }),
             cuts.end());
  wetness::Track track;
  track.name = "run";
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    wetness::TrackSegment seg;
    seg.duration_s = cuts[k + 1] - cuts[k];
    seg.water_mm = std::min(road.waterAt(cuts[k]), 50.0);
    seg.speed_start_mps = std::clamp(interpolate(t, speed_mps, cuts[k]), 0.0, 100.0);
    seg.speed_end_mps = std::clamp(interpolate(t, speed_mps, cuts[k + 1]), 0.0, 100.0);
    seg.gear = chooseGear(powertrain, std::min(seg.speed_start_mps, seg.speed_end_mps),
                          std::max(seg.speed_start_mps, seg.speed_end_mps));
    track.segments.push_back(seg);
  }
  track.validate(powertrain);
  wetness::SignalSimulator sim(track, sensor, powertrain, options.mount, seed);
  wetness::StreamingClassifier classifier(model, sim.sampleRate());
  std::vector<wetness::WetnessEstimate> out;
  const std::size_t block = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::lround(sim.sampleRate() * 1e-3)));  // 1 ms
  std::vector<double> buf(block);
  std::size_t done = 0;
  while (true) {
    const double tau = static_cast<double>(done) / sim.sampleRate();
    const std::size_t n = sim.generate(buf.data(), block);
    if (n == 0) break;
    const double v = interpolate(t, speed_mps, t0 + tau + 0.5 * n / sim.sampleRate());
    const std::size_t before = out.size();
    classifier.push(buf.data(), n, v, out);
    for (std::size_t i = before; i < out.size(); ++i) out[i].t += t0;
    done += n;
  }
  return out;
}

std::vector<ConditionSample> conditionRows(const std::vector<double>& t,
                                           const std::vector<wetness::WetnessEstimate>& windows) {
  std::vector<ConditionSample> rows;
  std::size_t i = 0;
  for (const wetness::WetnessEstimate& w : windows) {
    while (i < t.size() && t[i] < w.t) ++i;
    if (i == t.size()) break;
    ConditionSample c;
    c.row = i;
    const bool cls = wetness::hasClass(w.status) && w.road_class != wetness::RoadClass::kUnknown;
    c.wet_class = cls ? static_cast<int>(w.road_class) : -1;
    c.water_height_mm = cls ? w.water_mm : 0.0;
    c.wet_confidence = cls ? w.confidence : 0.0;
    c.wet_water_probability = cls ? w.water_probability : 0.0;
    if (!rows.empty() && rows.back().row == i) {
      rows.back() = c;
    } else {
      rows.push_back(c);
    }
  }
  return rows;
}

}  // namespace motomu
