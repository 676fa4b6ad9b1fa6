#pragma once
/// @file fused_estimator.hpp
/// Cause + effect: a wrapper around any friction estimator that turns the wetness classifier's
/// road condition into a prior on mu_max (docs/fusion.md).
///
/// Rule: a classifier window counts when it has a class (wetness::hasClass(status)) and
/// confidence >= min_confidence. When `confirm_windows` consecutive counting windows agree on a
/// class c different from the current condition, the condition becomes c and the inner
/// estimator is informed at the last window's time:
///   inner.inform(t, prior[c], sigma)
/// (mu_max ~ N(prior[c], sigma^2), its old belief replaced), after which the effect-based
/// estimator refines mu_max whenever the tyres are excited. A counting window of the current
/// condition resets the count; non-counting windows leave it. The first confirmed class of a
/// run also informs. Everything else (samples, estimates, statuses) is the inner estimator's.

#include <array>
#include <memory>
#include <string>
#include <string_view>

#include "motomu/models/estimator.hpp"
#include "motomu/models/estimator_factory.hpp"
#include "motomu/wetness/classifier.hpp"

namespace motomu {
class ConfigMap;
}  // namespace motomu

namespace motomu::fusion {

/// Options of the fusion (YAML `fusion:` of a `type: fused` estimator file).
struct FusionOptions {
  std::string classifier;  ///< trained wetness model file (resolved path; `classifier:`)
  /// mu_max prior per class dry, damp, wet, ponding (`prior: {dry, damp, wet, ponding}`).
  std::array<double, wetness::kRoadClasses> prior{1.0, 0.85, 0.65, 0.55};
  double min_confidence = 0.9;  ///< a window counts from this posterior on, in (0, 1]
  double sigma = 0.15;          ///< std of the prior, > 0
  int confirm_windows = 2;      ///< consecutive counting windows of a new class, >= 1
  /// @throws std::invalid_argument naming the field for a value out of range (prior in
  /// [0.01, 3], finite).
  void validate() const;
};

/// The fusion wrapper (registered type "fused").
class FusedEstimator final : public Estimator {
 public:
  /// @throws std::invalid_argument if inner is null or the options are invalid.
  FusedEstimator(std::unique_ptr<Estimator> inner, FusionOptions options,
                 wetness::WetnessModel classifier_model);
  Estimate update(const Sample& sample) override { return inner_->update(sample); }
  std::string_view name() const override { return "fused"; }
  /// Passed on to the inner estimator.
  void inform(double t, double prior_mean, double prior_sigma) override {
    inner_->inform(t, prior_mean, prior_sigma);
  }
  /// One classifier window (wetness::StreamingClassifier output), in time order, before the
  /// samples after w.t. Returns true when it informed the inner estimator.
  bool observe(const wetness::WetnessEstimate& w);
  /// Same from the log columns: class (wetness::RoadClass as int, -1 or NaN = none) and
  /// confidence at time t.
  bool observe(double t, int road_class, double confidence);

  const FusionOptions& options() const { return options_; }
  /// The classifier the fusion was configured with (for whoever classifies the raw signal).
  const wetness::WetnessModel& classifierModel() const { return model_; }
  const Estimator& inner() const { return *inner_; }
  /// The confirmed road condition (kUnknown before the first).
  wetness::RoadClass condition() const { return condition_; }
  long informs() const { return informs_; }  ///< priors passed on so far

 private:
  std::unique_ptr<Estimator> inner_;
  FusionOptions options_;
  wetness::WetnessModel model_;
  wetness::RoadClass condition_ = wetness::RoadClass::kUnknown;
  wetness::RoadClass candidate_ = wetness::RoadClass::kUnknown;
  int count_ = 0;
  long informs_ = 0;
};

/// Reads a `type: fused` config: `name`, `inner` (an estimator name -> the shipped
/// benchmarks/estimators/NAME.yaml, a path ending in .yaml relative to the file,
/// {use: NAME, model: {...}, options: {...}} (the shipped file, those keys replaced), or an
/// inline estimator config mapping; not itself fused) and `fusion: {classifier, prior: {dry, damp,
/// wet, ponding}, min_confidence, sigma, confirm_windows}`. Strict; errors name file, line,
/// key. @throws InputError.
std::unique_ptr<Estimator> buildFused(const ConfigMap& config, const EstimatorRegistry& registry);

/// Registers "fused" (a composite type: its inner estimator comes from `registry`).
void registerEstimators(EstimatorRegistry& registry);

}  // namespace motomu::fusion
