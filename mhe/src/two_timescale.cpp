/// @file two_timescale.cpp
/// TwoTimescaleEstimator (rule in two_timescale.hpp) and its `type: two-timescale` reader.

#include "motomu/mhe/two_timescale.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"

namespace motomu::mhe {

namespace {
/// The index among theta's errors (0 b, 1 gamma, 2 rho, 3 c_1, 4 c_2) of SlowParameters entry
/// j >= kAxOffset.
constexpr int kErrorOf[SlowParameters::kCount] = {-1, -1, 0, 2, 3, 4};
}  // namespace

double AdoptionOptions::threshold(int j) const {
  switch (j) {
    case SlowParameters::kStiffnessFront:
    case SlowParameters::kStiffnessRear:
      return stiffness;
    case SlowParameters::kAxOffset:
      return ax_offset;
    case SlowParameters::kRadiusScale:
      return radius_scale;
    default:
      return torque_scale;
  }
}

bool AdoptionOptions::significant(int j, double value, double sigma) const {
  return std::abs(value - SlowParameters::nominal(j)) > significance * sigma;
}

std::pair<double, double> AdoptionOptions::learnt(const SlowParameterEstimate& est, int j) const {
  const double v = est.parameters.value[j], sigma = est.sigma[j];
  const bool stiffness =
      j == SlowParameters::kStiffnessFront || j == SlowParameters::kStiffnessRear;
  if (!stiffness || !(trend_significance > 0.0) || !est.trend_given[j]) return {v, sigma};
  const double r = est.trend[j], sr = est.trend_sigma[j];
  if (std::abs(r) > trend_significance * sr) return {v, sigma};
  const double half = 0.5 * est.span_s;
  const double var = sigma * sigma + half * half * sr * sr - 2.0 * half * est.trend_covariance[j];
  return {v - r * half, std::sqrt(std::max(var, 0.0))};
}

double AdoptionOptions::handedOn(const SlowParameterEstimate& est, int j,
                                 const SlowParameterOptions& o) const {
  const auto [v, sigma] = learnt(est, j);
  const bool stiffness =
      j == SlowParameters::kStiffnessFront || j == SlowParameters::kStiffnessRear;
  const bool direction = drift_direction == DriftDirection::kBoth || est.rate[j] > 0.0;
  if (stiffness && drift_significance > 0.0 && est.rate_given[j] && direction &&
      std::abs(est.rate[j]) > drift_significance * est.rate_sigma[j]) {
    const double lead = std::clamp(est.t + 0.5 * o.period_s - est.center_t[j], 0.0, o.window_s);
    return std::clamp(v + est.rate[j] * lead, o.slip_stiffness.min, o.slip_stiffness.max);
  }
  return significant(j, v, sigma) ? v : SlowParameters::nominal(j);
}

void AdoptionOptions::validate() const {
  const std::pair<const char*, double> fields[] = {{"adopt.stiffness", stiffness},
                                                   {"adopt.ax_offset", ax_offset},
                                                   {"adopt.radius_scale", radius_scale},
                                                   {"adopt.torque_scale", torque_scale}};
  for (const auto& [name, v] : fields) {
    if (!(v > 0.0 && v <= 10.0))
      throw std::invalid_argument(std::string(name) + " must be in (0, 10]");
  }
  if (!(significance >= 0.0 && significance <= 10.0))
    throw std::invalid_argument("adopt.significance must be in [0, 10]");
  if (!(drift_significance >= 0.0 && drift_significance <= 10.0))
    throw std::invalid_argument("adopt.drift_significance must be in [0, 10]");
  if (!(trend_significance >= 0.0 && trend_significance <= 10.0))
    throw std::invalid_argument("adopt.trend_significance must be in [0, 10]");
}

TwoTimescaleEstimator::TwoTimescaleEstimator(std::unique_ptr<Estimator> fast,
                                             std::unique_ptr<SlowParameterEstimator> slow,
                                             AdoptionOptions adopt)
    : fast_(std::move(fast)), slow_(std::move(slow)), adopt_(adopt) {
  if (!fast_ || !slow_)
    throw std::invalid_argument("TwoTimescaleEstimator: no fast or slow estimator");
  adopt_.validate();
  // The fast estimator must take every entry the slow one estimates (nominal until learnt).
  const SlowParameterEstimate& prior = slow_->latest();
  for (int j = 0; j < SlowParameters::kCount; ++j) {
    if (prior.parameters.given[j]) adopted_.set(j, SlowParameters::nominal(j));
  }
  if (!fast_->setSlowParameters(adopted_)) {
    throw std::invalid_argument(
        "the fast estimator '" + std::string(fast_->name()) +
        "' cannot take the slow estimator's parameters (it estimates one of them itself, e.g. "
        "slip_stiffness or an error block in mode estimate, or it has no such model entries)");
  }
}

Estimate TwoTimescaleEstimator::update(const Sample& sample) {
  const auto start = std::chrono::steady_clock::now();
  Estimate e = fast_->update(sample);
  if (slow_->update(sample, e.mu_max)) {
    const SlowParameterEstimate& est = slow_->latest();
    SlowParameters next = adopted_;
    bool any = false;
    for (int j = 0; est.available && j < SlowParameters::kCount; ++j) {
      if (est.parameters.given[j] && adopt_.learnt(est, j).second <= adopt_.threshold(j)) {
        next.set(j, adopt_.handedOn(est, j, slow_->options()));
        any = true;
      }
    }
    if (any && fast_->setSlowParameters(next)) {
      adopted_ = next;
      ++adoptions_;
    }
  }
  // The slow estimate in the stiffness and error fields (the prior before the first solve).
  const SlowParameterEstimate& est = slow_->latest();
  if (est.parameters.given[SlowParameters::kStiffnessFront]) {
    e.stiffness_count = 2;
    const double learned = slow_->options().slip_stiffness.learned_sigma;
    e.stiffness_learned = true;
    for (int i = 0; i < 2; ++i) {
      e.stiffness[i] = est.parameters.value[i];
      e.stiffness_sigma[i] = est.sigma[i];
      e.stiffness_learned = e.stiffness_learned && est.sigma[i] <= learned;
    }
  }
  for (int j = SlowParameters::kAxOffset; j < SlowParameters::kCount; ++j) {
    if (est.parameters.given[j])
      e.setEstimatedError(kErrorOf[j], est.parameters.value[j], est.sigma[j]);
  }
  e.update_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  return e;
}

std::unique_ptr<Estimator> buildTwoTimescale(const ConfigMap& config,
                                             const EstimatorRegistry& registry,
                                             const BuildContext& context) {
  config.string("type");
  config.string("name", "two-timescale");
  config.string("description", "");
  const ConfigMap fast_config = innerEstimatorConfig(config, "fast");
  if (fast_config.has("type") && fast_config.string("type") == "two-timescale") {
    config.fail("fast", "the fast estimator of a two-timescale estimator cannot be one itself");
  }
  // The slow estimator models the bike and tyres of `model:` here, else of the fast config.
  EstimatorModel model;
  if (config.has("model")) {
    model = EstimatorModel::fromConfig(config.map("model"), context.bike_file);
  } else {
    config.allow("model");
    const YAML::Node node = fast_config.yaml()["model"];
    model =
        EstimatorModel::fromConfig(ConfigMap(node.IsDefined() ? node : YAML::Node(),
                                             fast_config.file(), fast_config.qualified("model")),
                                   context.bike_file);
  }
  SlowParameterOptions slow_options;
  if (config.has("slow")) {
    slow_options = SlowParameterOptions::fromConfig(config.map("slow"));
  } else {
    config.allow("slow");
  }
  AdoptionOptions adopt;
  if (config.has("adopt")) {
    const ConfigMap a = config.map("adopt");
    adopt.stiffness = a.number("stiffness", adopt.stiffness, 1e-6, 10.0);
    adopt.ax_offset = a.number("ax_offset", adopt.ax_offset, 1e-6, 10.0);
    adopt.radius_scale = a.number("radius_scale", adopt.radius_scale, 1e-6, 10.0);
    adopt.torque_scale = a.number("torque_scale", adopt.torque_scale, 1e-6, 10.0);
    adopt.significance = a.number("significance", adopt.significance, 0.0, 10.0);
    adopt.drift_significance = a.number("drift_significance", adopt.drift_significance, 0.0, 10.0);
    adopt.trend_significance = a.number("trend_significance", adopt.trend_significance, 0.0, 10.0);
    adopt.drift_direction = a.choice("drift_direction", "both", {"both", "stiffening"}) == "both"
                                ? DriftDirection::kBoth
                                : DriftDirection::kStiffening;
    a.finish();
  } else {
    config.allow("adopt");
  }
  config.finish();
  std::unique_ptr<Estimator> fast = registry.build(fast_config, context);
  auto slow = std::make_unique<SlowParameterEstimator>(model, slow_options);
  try {
    return std::make_unique<TwoTimescaleEstimator>(std::move(fast), std::move(slow), adopt);
  } catch (const std::invalid_argument& e) {
    config.fail("fast", e.what());
  }
}

void registerTwoTimescaleEstimator(EstimatorRegistry& registry) {
  registry.addComposite(
      "two-timescale",
      [](const ConfigMap& config, const EstimatorRegistry& r, const BuildContext& context) {
        return buildTwoTimescale(config, r, context);
      },
      // The fast estimator's traits; the slow solves add about as much as an MHE's replay.
      [](const ConfigMap& config, const EstimatorRegistry& r) {
        EstimatorTraits t = r.traits(innerEstimatorConfig(config, "fast"));
        t.relative_cost += 50.0;
        return t;
      });
}

}  // namespace motomu::mhe
