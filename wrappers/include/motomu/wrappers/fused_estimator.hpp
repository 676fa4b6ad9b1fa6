#pragma once
/// @file fused_estimator.hpp
/// Cause + effect: a wrapper around any friction estimator that turns the wetness classifier's
/// road condition into a prior on mu_max (docs/fusion.md).
///
/// Rule: a classifier window counts when it has a class (wetness::hasClass(status)) and
/// confidence >= min_confidence, or, while the condition is not a water class, when its class
/// is a water class and its water posterior (1 - P(dry)) >= min_confidence. When
/// `confirm_windows` consecutive counting windows agree on a class c different from the
/// current condition, the condition becomes c and the inner estimator is informed at the last
/// window's time:
///   inner.inform(t, prior[c], sigma)
/// (mu_max ~ N(prior[c], sigma^2), its old belief replaced), after which the effect-based
/// estimator refines mu_max whenever the tyres are excited. A counting window of the current
/// condition resets the count; non-counting windows leave it. The first confirmed class of a
/// run also informs. A change between two water classes (damp, wet, ponding: the classifier
/// confuses neighbouring ones, dry with none) needs, besides the consecutive windows, more than
/// half of the water-class windows among the last `vote_windows` counting windows. A change
/// whose prior is within `min_prior_change` of the prior in force,
///   |prior[c] - prior[p]| <= min_prior_change * prior[p]   (p: the class last informed),
/// is no news about mu_max (e.g. the classifier's wet/ponding confusion on one road): the
/// condition becomes c, but nothing is informed and the prior of p, its hold and its
/// excitation stay in force.
///
/// Hold: at low excitation the effect-based estimators cannot tell mu_max (their estimate
/// drifts with the measurement noise), so while the tyres stay unexcited the sensor's
/// condition is the better knowledge. For a held class (FusionHold::classes) every further
/// counting window of the current condition restates the prior,
///   inner.inform(t, prior[c], sigma),
/// as long as the excitation since the condition was confirmed has stayed below `below`:
///   u(t) = LP_tau(min(|a_x|, 2 g)) / (g prior[c]) < below   (first-order low-pass, time constant tau_s)
/// (whole-bike utilisation of the prior; |a_x| <= g mu_max always), and the estimate is the
/// prior itself (mu_max = prior[c], mu_sigma = sigma, status kHold where the inner said kOk).
/// Once u reaches `below` the data own the estimate until the condition changes.
/// Everything else (samples, states, other statuses) is the inner estimator's.

#include <array>
#include <memory>
#include <string>
#include <string_view>

#include "motomu/estimation/estimator.hpp"
#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/wetness/classifier.hpp"

namespace motomu {
class ConfigMap;
}  // namespace motomu

namespace motomu::fusion {

/// Holding a class's prior while the tyres are unexcited (YAML `fusion.hold`).
struct FusionHold {
  /// Excitation u (filtered |a_x| / (g prior)) below which a confirming window restates the
  /// prior, in [0, 1]; 0 = never restate.
  double below = 0.5;
  double tau_s = 0.2;  ///< time constant of the |a_x| low-pass, s, in (0, 10]
  /// The classes held (dry, damp, wet, ponding). Held by default are the classes whose prior
  /// is within the band of mu_max over the class's whole water range on the reference road
  /// (wet, ponding); not dry (a road the sensor sees as dry can still be oily or sandy) and not
  /// damp (0.01-0.2 mm spans mu_max 0.90-1.27 on asphalt: its prior can be 17 % high).
  std::array<bool, wetness::kRoadClasses> classes{false, false, true, true};
  double gravity = 9.81;  ///< m/s^2
};

/// Options of the fusion (YAML `fusion:` of a `type: fused` estimator file).
struct FusionOptions {
  std::string classifier;  ///< trained wetness model file (resolved path; `classifier:`)
  /// mu_max prior per class dry, damp, wet, ponding (`prior: {dry, damp, wet, ponding}`).
  std::array<double, wetness::kRoadClasses> prior{1.0, 0.85, 0.65, 0.55};
  /// a window counts from this posterior of its class on (off a water road: of water, any
  /// class), in (0, 1]
  double min_confidence = 0.9;
  double sigma = 0.15;      ///< std of the prior, > 0
  int confirm_windows = 2;  ///< consecutive counting windows of a new class, >= 1
  /// Counting windows over whose water-class windows a change between two water classes must
  /// have the majority, in [1, kMaxVoteWindows]; 1 = the consecutive windows alone.
  int vote_windows = 8;
  static constexpr int kMaxVoteWindows = 64;
  /// A confirmed change informs only when the new prior differs from the prior in force by
  /// more than this fraction of it, in [0, 1); 0 = every change informs.
  double min_prior_change = 0.1;
  FusionHold hold;  ///< restating the prior while unexcited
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
  /// The inner estimator's update; also follows the excitation for the hold.
  Estimate update(const Sample& sample) override;
  std::string_view name() const override { return "fused"; }
  /// Passed on to the inner estimator.
  void inform(double t, double prior_mean, double prior_sigma) override {
    inner_->inform(t, prior_mean, prior_sigma);
  }
  /// Passed on to the inner estimator.
  bool setSlowParameters(const SlowParameters& p) override { return inner_->setSlowParameters(p); }
  /// One classifier window (wetness::StreamingClassifier output), in time order, before the
  /// samples after w.t. Returns true when it informed the inner estimator (a change or a
  /// restated prior).
  bool observe(const wetness::WetnessEstimate& w);
  /// Same from the log columns: class (wetness::RoadClass as int, -1 = none), its posterior
  /// `confidence` and `water_probability` (1 - posterior of dry; NaN = unknown) at time t.
  bool observe(double t, int road_class, double confidence, double water_probability);
  /// Same without the water posterior (a log without that column): the class's own posterior
  /// stands for it.
  bool observe(double t, int road_class, double confidence);

  const FusionOptions& options() const { return options_; }
  /// The classifier the fusion was configured with (for whoever classifies the raw signal).
  const wetness::WetnessModel& classifierModel() const { return model_; }
  const Estimator& inner() const { return *inner_; }
  /// The confirmed road condition (kUnknown before the first).
  wetness::RoadClass condition() const { return condition_; }
  /// The class whose prior is in force (the last one informed; kUnknown before the first).
  wetness::RoadClass priorClass() const { return prior_class_; }
  long informs() const { return informs_; }    ///< condition changes passed on so far
  long restates() const { return restates_; }  ///< priors restated while unexcited so far
  /// Confirmed changes not passed on (prior within min_prior_change of the one in force).
  long relabels() const { return relabels_; }
  /// The excitation u of the hold (filtered |a_x| / (g prior of the condition)); 0 before a
  /// condition is confirmed.
  double excitation() const;
  /// Whether u has reached hold.below since the condition was confirmed.
  bool excited() const { return excited_; }
  /// Whether the estimate is the held prior (a held class, not yet excited, hold on).
  bool holding() const;

 private:
  std::unique_ptr<Estimator> inner_;
  FusionOptions options_;
  wetness::WetnessModel model_;
  wetness::RoadClass condition_ = wetness::RoadClass::kUnknown;
  wetness::RoadClass candidate_ = wetness::RoadClass::kUnknown;
  wetness::RoadClass prior_class_ = wetness::RoadClass::kUnknown;
  /// The classes of the last counting windows (a ring of vote_windows entries).
  std::array<wetness::RoadClass, FusionOptions::kMaxVoteWindows> recent_{};
  int recent_count_ = 0;
  int recent_next_ = 0;
  /// Whether c has more than half of the water-class windows among the last vote_windows.
  bool majority(wetness::RoadClass c) const;
  /// prior[prior_class_] (prior_class_ known).
  double priorInForce() const;
  int count_ = 0;
  long informs_ = 0;
  long restates_ = 0;
  long relabels_ = 0;
  double ax_filtered_ = 0.0;  ///< LP_tau(min(|a_x|, 2 g)), m/s^2
  double last_t_ = 0.0;
  bool have_sample_ = false;
  bool excited_ = false;
};

/// Reads a `type: fused` config: `name`, `inner` (an estimator name -> the shipped
/// benchmarks/estimators/NAME.yaml, a .yaml path relative to the file, `{use: NAME, model: {...},
/// options: {...}}` (the shipped file, those keys replaced), or an inline estimator config; not
/// fused) and `fusion:` with `classifier`, `prior: {dry, damp, wet, ponding}`, `min_confidence`,
/// `sigma`, `confirm_windows`, `vote_windows`, `min_prior_change`, `hold: {below, tau_s, classes:
/// {dry, damp, wet, ponding}}`. The inner estimator is built with `context` (e.g. the bike of a
/// suite case). Strict; errors name file, line, key. @throws InputError.
std::unique_ptr<Estimator> buildFused(const ConfigMap& config, const EstimatorRegistry& registry,
                                      const BuildContext& context = {});

/// Registers "fused" (a composite type: its inner estimator comes from `registry`).
void registerEstimators(EstimatorRegistry& registry);

}  // namespace motomu::fusion
