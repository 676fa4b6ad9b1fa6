#pragma once
/// @file sawtooth_stream.hpp
/// The sample stream of the estimator micro benchmarks: 24 s of paper_sawtooth at e = 0.8 (two
/// friction levels, six drive/brake pairs, seed of the scenario), replayed in a loop with
/// continuing time stamps so that an estimator never sees time go backwards.
#include <cstddef>
#include <vector>

#include "motomu/estimation/estimator.hpp"
#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"

namespace motomu::micro {

/// The 24 s log, simulated once per process.
inline const std::vector<Sample>& sawtoothSamples() {
  static const std::vector<Sample> s = [] {
    Scenario sc = Scenario::fromYamlFile(dataPath("benchmarks/scenarios/paper_sawtooth.yaml"));
    sc.duration = 24.0;
    sc.setExcitation(0.8);
    return simulate(sc).log.samples;
  }();
  return s;
}

/// Endless replay of sawtoothSamples(): each pass is shifted by the log's length plus one
/// sample period.
class LoopedStream {
 public:
  LoopedStream()
      : samples_(sawtoothSamples()),
        period_(samples_.back().t - samples_.front().t + (samples_[1].t - samples_[0].t)) {}

  Sample next() {
    Sample s = samples_[k_];
    s.t += offset_;
    if (++k_ == samples_.size()) {
      k_ = 0;
      offset_ += period_;
    }
    return s;
  }

 private:
  const std::vector<Sample>& samples_;
  double period_;
  std::size_t k_ = 0;
  double offset_ = 0.0;
};

}  // namespace motomu::micro
