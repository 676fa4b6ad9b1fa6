/// @file full_information.cpp
/// FullInformationEstimator: the MHE over a long window (full_information.hpp).

#include "motomu/mhe/full_information.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "motomu/core/config.hpp"
#include "motomu/core/option_reader.hpp"

namespace motomu::mhe {

namespace {

constexpr int kMaxNodes = 500;  ///< the MHE's horizon limit

int windowNodes(double window_s, double rate) {
  return static_cast<int>(std::ceil(window_s * rate - 1e-9));
}

}  // namespace

FullInformationOptions::FullInformationOptions() {
  mhe.rate = 25.0;            // as the shipped MHE
  mhe.ipopt.budget_ms = 0.0;  // offline: no wall-clock budget
  mhe.horizon = windowNodes(window_s, mhe.rate);
  // A 12 s window has ~1200 variables: Ceres' sparse trust-region path and its own step-size
  // tolerance, not the MHE's dense TinySolver (its normal equations are dense n x n).
  mhe.ceres.minimizer = CeresOptions().minimizer;
  mhe.ceres.parameter_tolerance = CeresOptions().parameter_tolerance;
}

std::vector<NumericOption> FullInformationOptions::numericOptions() {
  std::vector<NumericOption> all;
  for (const NumericOption& o : MheOptions::numericOptions()) {
    if (o.key != "horizon") all.push_back(o);
  }
  NumericOption w;
  w.key = "window_s";
  w.min = 0.01;
  w.max = 500.0;
  w.scale = OptionScale::kLog;
  w.kind = OptionKind::kReal;
  all.push_back(w);
  return all;
}

MheOptions FullInformationOptions::windowOptions() const {
  MheOptions o = mhe;
  const int nodes = windowNodes(window_s, mhe.rate);
  if (!(nodes >= 1 && nodes <= kMaxNodes)) {
    throw std::invalid_argument("full-information: window_s rate = " + std::to_string(nodes) +
                                " nodes, must be in [1, 500]");
  }
  o.horizon = nodes;
  return o;
}

FullInformationOptions FullInformationOptions::fromConfig(const ConfigMap& map) {
  if (map.has("horizon")) {
    map.fail("horizon",
             "not an option of full-information: the window is window_s (s), its node count "
             "window_s x rate");
  }
  FullInformationOptions o;
  o.window_s = map.number("window_s", o.window_s, 0.01, 500.0);
  // Reads every MHE key; budget_ms defaults to 0 here (offline), not to the MHE's 20 ms.
  // The MHE reader starts from MheOptions' defaults: the full-information defaults that differ
  // (rate 25 Hz) are applied where the key is absent.
  o.mhe = MheOptions::fromConfig(map);
  if (!map.has("rate")) o.mhe.rate = FullInformationOptions().mhe.rate;
  if (!map.has("budget_ms")) o.mhe.ipopt.budget_ms = 0.0;
  const YAML::Node ceres = map.has("ceres") ? map.yaml()["ceres"] : YAML::Node();
  if (!ceres || !ceres["minimizer"])
    o.mhe.ceres.minimizer = FullInformationOptions().mhe.ceres.minimizer;
  if (!ceres || !ceres["parameter_tolerance"])
    o.mhe.ceres.parameter_tolerance = FullInformationOptions().mhe.ceres.parameter_tolerance;
  const int nodes = windowNodes(o.window_s, o.mhe.rate);
  if (nodes > kMaxNodes || nodes < 1) {
    map.fail("window_s", "window_s x rate = " + std::to_string(nodes) +
                             " nodes; expected 1 to 500 (shorten the window or lower the rate)");
  }
  o.mhe.horizon = nodes;
  return o;
}

FullInformationEstimator::FullInformationEstimator(const EstimatorModel& model,
                                                   const FullInformationOptions& options)
    : options_(options), mhe_(std::make_unique<MheEstimator>(model, options.windowOptions())) {}

FullInformationEstimator::~FullInformationEstimator() = default;

Estimate FullInformationEstimator::update(const Sample& sample) { return mhe_->update(sample); }

void FullInformationEstimator::inform(double t, double prior_mean, double prior_sigma) {
  mhe_->inform(t, prior_mean, prior_sigma);
}

const MheStatistics& FullInformationEstimator::statistics() const { return mhe_->statistics(); }

}  // namespace motomu::mhe
