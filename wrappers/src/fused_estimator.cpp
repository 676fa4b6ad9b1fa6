/// @file fused_estimator.cpp
/// FusedEstimator (rule in fused_estimator.hpp) and its `type: fused` reader.
#include "motomu/wrappers/fused_estimator.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>

#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/core/path_checks.hpp"

namespace motomu::fusion {

namespace {
/// Damp, wet or ponding (the classes the classifier confuses with their neighbours).
bool isWater(wetness::RoadClass r) {
  return r != wetness::RoadClass::kDry && r != wetness::RoadClass::kUnknown;
}
}  // namespace

void FusionOptions::validate() const {
  for (std::size_t c = 0; c < prior.size(); ++c) {
    if (!(prior[c] >= 0.01 && prior[c] <= 3.0)) {
      throw std::invalid_argument(std::string("prior.") +
                                  wetness::toString(static_cast<wetness::RoadClass>(c)) +
                                  " must be in [0.01, 3]");
    }
  }
  if (!(min_confidence > 0.0 && min_confidence <= 1.0)) {
    throw std::invalid_argument("min_confidence must be in (0, 1]");
  }
  if (!(sigma > 0.0 && sigma <= 3.0)) throw std::invalid_argument("sigma must be in (0, 3]");
  if (confirm_windows < 1) throw std::invalid_argument("confirm_windows must be >= 1");
  if (vote_windows < 1 || vote_windows > kMaxVoteWindows) {
    throw std::invalid_argument("vote_windows must be in [1, " + std::to_string(kMaxVoteWindows) +
                                "]");
  }
  if (!(min_prior_change >= 0.0 && min_prior_change < 1.0)) {
    throw std::invalid_argument("min_prior_change must be in [0, 1)");
  }
  if (!(hold.below >= 0.0 && hold.below <= 1.0)) {
    throw std::invalid_argument("hold.below must be in [0, 1]");
  }
  if (!(hold.tau_s > 0.0 && hold.tau_s <= 10.0)) {
    throw std::invalid_argument("hold.tau_s must be in (0, 10]");
  }
  if (!(hold.gravity > 0.0 && hold.gravity < 100.0)) {
    throw std::invalid_argument("hold.gravity must be in (0, 100)");
  }
}

FusedEstimator::FusedEstimator(std::unique_ptr<Estimator> inner, FusionOptions options,
                               wetness::WetnessModel classifier_model)
    : inner_(std::move(inner)), options_(std::move(options)), model_(std::move(classifier_model)) {
  if (!inner_) throw std::invalid_argument("FusedEstimator: no inner estimator");
  options_.validate();
}

Estimate FusedEstimator::update(const Sample& sample) {
  // Excitation of the hold: first-order low-pass of |a_x| (clipped at 2 g so that a spike
  // cannot open the hold), sample-time aware; missing a_x or time leaves it.
  if (std::isfinite(sample.ax) && std::isfinite(sample.t)) {
    const double a = std::min(std::abs(sample.ax), 2.0 * options_.hold.gravity);
    if (!have_sample_) {
      ax_filtered_ = a;
    } else {
      const double dt = std::clamp(sample.t - last_t_, 0.0, options_.hold.tau_s);
      ax_filtered_ += dt / options_.hold.tau_s * (a - ax_filtered_);
    }
    have_sample_ = true;
    last_t_ = sample.t;
    if (!excited_ && prior_class_ != wetness::RoadClass::kUnknown &&
        excitation() >= options_.hold.below) {
      excited_ = true;
    }
  }
  Estimate e = inner_->update(sample);
  if (holding()) {
    // The inner estimator runs on (restated at every confirming window); the answer is the
    // class's prior until the tyres are excited.
    e.mu_max = priorInForce();
    e.mu_sigma = options_.sigma;
    if (e.status == EstimateStatus::kOk) e.status = EstimateStatus::kHold;
  }
  return e;
}

bool FusedEstimator::holding() const {
  return prior_class_ != wetness::RoadClass::kUnknown &&
         options_.hold.classes[static_cast<std::size_t>(prior_class_)] && !excited_ &&
         options_.hold.below > 0.0;
}

double FusedEstimator::excitation() const {
  if (prior_class_ == wetness::RoadClass::kUnknown) return 0.0;
  return ax_filtered_ / (options_.hold.gravity * priorInForce());
}

bool FusedEstimator::observe(const wetness::WetnessEstimate& w) {
  if (!wetness::hasClass(w.status)) return false;
  return observe(w.t, static_cast<int>(w.road_class), w.confidence, w.water_probability);
}

bool FusedEstimator::observe(double t, int road_class, double confidence) {
  // Without the water posterior: the class's own is its lower bound on a water class.
  return observe(t, road_class, confidence, confidence);
}

bool FusedEstimator::observe(double t, int road_class, double confidence,
                             double water_probability) {
  if (!std::isfinite(t) || road_class < 0 ||
      road_class >= static_cast<int>(wetness::kRoadClasses)) {
    return false;  // no class: neither confirms nor breaks a change
  }
  const auto c = static_cast<wetness::RoadClass>(road_class);
  // Off a water road the question is "water or not": the classifier never confuses dry with
  // wet or ponding, so a water window counts when water of any class is confident.
  const bool counts =
      confidence >= options_.min_confidence ||
      (!isWater(condition_) && isWater(c) && water_probability >= options_.min_confidence);
  if (!counts) return false;  // not confident: neither confirms nor breaks a change
  recent_[static_cast<std::size_t>(recent_next_)] = c;
  recent_next_ = (recent_next_ + 1) % options_.vote_windows;
  recent_count_ = std::min(recent_count_ + 1, options_.vote_windows);
  if (c == condition_) {
    count_ = 0;
    // Still the same road and the tyres not yet excited: the prior is the better knowledge.
    if (!holding()) return false;
    inner_->inform(t, priorInForce(), options_.sigma);
    ++restates_;
    return true;
  }
  if (c != candidate_) {
    candidate_ = c;
    count_ = 0;
  }
  if (++count_ < options_.confirm_windows) return false;
  // Neighbouring water classes are confused: such a change also needs the majority.
  if (isWater(condition_) && isWater(c) && !majority(c)) return false;
  condition_ = c;
  count_ = 0;
  const double prior = options_.prior[static_cast<std::size_t>(c)];
  if (prior_class_ != wetness::RoadClass::kUnknown) {
    const double in_force = priorInForce();
    if (std::abs(prior - in_force) <= options_.min_prior_change * in_force) {
      ++relabels_;  // the same mu_max to within min_prior_change: no news
      return false;
    }
  }
  prior_class_ = c;
  excited_ = false;
  inner_->inform(t, prior, options_.sigma);
  ++informs_;
  return true;
}

double FusedEstimator::priorInForce() const {
  return options_.prior[static_cast<std::size_t>(prior_class_)];
}

bool FusedEstimator::majority(wetness::RoadClass c) const {
  // Among the water windows only: just after leaving dry the ring still holds dry windows, and
  // the first water classes seen settle without waiting for them to leave the ring.
  int votes = 0, water = 0;
  for (int i = 0; i < recent_count_; ++i) {
    const wetness::RoadClass r = recent_[static_cast<std::size_t>(i)];
    if (r == c) ++votes;
    if (isWater(r)) ++water;
  }
  return 2 * votes > water;
}

std::unique_ptr<Estimator> buildFused(const ConfigMap& config, const EstimatorRegistry& registry,
                                      const BuildContext& context) {
  config.string("type");
  config.string("name", "fused");
  config.string("description", "");
  const ConfigMap inner_config = innerEstimatorConfig(config);
  if (inner_config.has("type") && inner_config.string("type") == "fused") {
    config.fail("inner", "the inner estimator of a fused estimator cannot be fused itself");
  }
  std::unique_ptr<Estimator> inner = registry.build(inner_config, context);
  const ConfigMap f = config.map("fusion");
  FusionOptions o;
  o.classifier = f.path("classifier", dataPath("data/wetness/fender.yaml"));
  if (!pathExists(o.classifier)) {
    f.fail("classifier", "classifier model not found: " + o.classifier);
  }
  if (f.has("prior")) {
    const ConfigMap p = f.map("prior");
    for (std::size_t c = 0; c < o.prior.size(); ++c) {
      const char* key = wetness::toString(static_cast<wetness::RoadClass>(c));
      o.prior[c] = p.number(key, o.prior[c], 0.01, 3.0);
    }
    p.finish();
  } else {
    f.allow("prior");
  }
  o.min_confidence = f.number("min_confidence", o.min_confidence, 1e-6, 1.0);
  o.sigma = f.number("sigma", o.sigma, 1e-6, 3.0);
  o.confirm_windows = f.integer("confirm_windows", o.confirm_windows, 1, 1000);
  o.vote_windows =
      f.integer("vote_windows", o.vote_windows, 1, fusion::FusionOptions::kMaxVoteWindows);
  o.min_prior_change = f.number("min_prior_change", o.min_prior_change, 0.0, 0.999);
  if (f.has("hold")) {
    const ConfigMap h = f.map("hold");
    o.hold.below = h.number("below", o.hold.below, 0.0, 1.0);
    o.hold.tau_s = h.number("tau_s", o.hold.tau_s, 1e-3, 10.0);
    if (h.has("classes")) {
      const ConfigMap cl = h.map("classes");
      for (std::size_t c = 0; c < o.hold.classes.size(); ++c) {
        const char* key = wetness::toString(static_cast<wetness::RoadClass>(c));
        o.hold.classes[c] = cl.boolean(key, o.hold.classes[c]);
      }
      cl.finish();
    } else {
      h.allow("classes");
    }
    h.finish();
  } else {
    f.allow("hold");
  }
  f.finish();
  config.finish();
  wetness::WetnessModel model = wetness::WetnessModel::fromYamlFile(o.classifier);
  return std::make_unique<FusedEstimator>(std::move(inner), std::move(o), std::move(model));
}

void registerEstimators(EstimatorRegistry& registry) {
  registry.addComposite(
      "fused",
      [](const ConfigMap& config, const EstimatorRegistry& r, const BuildContext& context) {
        return buildFused(config, r, context);
      },
      // A fused estimator costs and runs as its inner one (fusion adds one window per 25 ms).
      [](const ConfigMap& config, const EstimatorRegistry& r) {
        return r.traits(innerEstimatorConfig(config));
      });
}

}  // namespace motomu::fusion
