#pragma once
/// @file road_signal.hpp
/// The wetness sensor alongside a simulated vehicle run: the road's water heights under the
/// run's speed trace become a wetness::Track, the sensor signal is simulated at its sample rate
/// (wetness::SignalSimulator) and classified by a trained model (StreamingClassifier), giving
/// the classifier's windows at the classification rate in the run's time.

#include <cstdint>
#include <string>
#include <vector>

#include "motomu/log/log.hpp"
#include "motomu/simulation/surface.hpp"
#include "motomu/wetness/classifier.hpp"
#include "motomu/wetness/signal_model.hpp"

namespace motomu {

/// How the sensor is simulated beside a run.
struct RoadSignalOptions {
  wetness::Mount mount = wetness::Mount::kFender;  ///< sensor position
  std::string sensor_file;      ///< sensor parameters ("" = data/wetness/sensor.yaml)
  std::string powertrain_file;  ///< gears/engine ("" = data/wetness/sport_tourer_powertrain.yaml)
  double piece_s = 0.1;         ///< track pieces: linear speed ramps of this length, s (> 0)
};

/// Classifier windows of a run: times `t` (s, increasing) and speeds `speed_mps` of the run
/// (same length), water heights from `road` (non-empty); each window's t in the run's time.
/// Gear per piece: the highest gear whose engine speed stays within [1.5 idle, 0.9 max] rpm
/// over the piece (gear 1 otherwise). Deterministic in `seed`.
/// @throws std::invalid_argument for mismatched or empty inputs, InputError for bad files.
std::vector<wetness::WetnessEstimate> classifyRun(
    const SurfaceRoad& road, const std::vector<double>& t, const std::vector<double>& speed_mps,
    const wetness::WetnessModel& model, std::uint64_t seed, const RoadSignalOptions& options = {});

/// The windows as log rows (MeasurementLog::conditions): each on the first sample time >=
/// its end (a later window on the same row replaces an earlier one; windows after the last
/// sample are dropped); a window without a class has wet_class -1 and confidence 0.
std::vector<ConditionSample> conditionRows(const std::vector<double>& t,
                                           const std::vector<wetness::WetnessEstimate>& windows);

}  // namespace motomu
