/// @file test_fused_estimator.cpp
/// The fusion wrapper: the change rule (confidence, confirmation, prior per class), the
/// config reader (strict, errors name the key), the conformance fixture on a fused EKF, and
/// the wetness signal beside a run (wet patch seen, oil not seen).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "estimator_conformance.hpp"
#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/ekf/register.hpp"
#include "motomu/simulation/road_signal.hpp"
#include "motomu/simulation/surface.hpp"
#include "motomu/wrappers/fused_estimator.hpp"
#include "temp_files.hpp"

namespace motomu {
namespace {

namespace fs = std::filesystem;
using wetness::RoadClass;

/// Records inform() calls; update() echoes a fixed estimate.
class Recorder final : public Estimator {
 public:
  Estimate update(const Sample& s) override {
    Estimate e;
    e.t = s.t;
    e.mu_max = mu;
    e.mu_sigma = sigma;
    return e;
  }
  std::string_view name() const override { return "recorder"; }
  void inform(double t, double m, double s) override {
    checkPrior(t, m, s);
    times.push_back(t);
    mu = m;
    sigma = s;
  }
  std::vector<double> times;
  double mu = 1.0, sigma = 0.01;
};

EstimatorRegistry registry() {
  EstimatorRegistry r;
  ekf::registerEstimators(r);
  fusion::registerEstimators(r);
  return r;
}

using test_support::tempPath;

/// A fused Recorder with options o and the shipped fender classifier; *rec is the inner.
fusion::FusedEstimator makeFused(Recorder** rec, const fusion::FusionOptions& o) {
  auto inner = std::make_unique<Recorder>();
  *rec = inner.get();
  return fusion::FusedEstimator(std::move(inner), o,
                                wetness::WetnessModel::fromYamlFile(std::string(MOTOMU_DATA_DIR) +
                                                                    "/data/wetness/fender.yaml"));
}

/// The options most tests use: priors 1.0 / 0.8 / 0.6 / 0.5, sigma 0.2, no vote.
fusion::FusionOptions testOptions() {
  fusion::FusionOptions o;
  o.prior = {1.0, 0.8, 0.6, 0.5};
  o.min_confidence = 0.9;
  o.sigma = 0.2;
  o.confirm_windows = 2;
  o.vote_windows = 1;  // the consecutive windows alone (the vote has its own test)
  return o;
}

fusion::FusedEstimator makeFused(Recorder** rec) { return makeFused(rec, testOptions()); }

TEST(FusedEstimator, ConfidentConfirmedChangeInformsWithTheClassPrior) {
  Recorder* rec = nullptr;
  fusion::FusedEstimator f = makeFused(&rec);
  const int dry = static_cast<int>(RoadClass::kDry), wet = static_cast<int>(RoadClass::kWet);
  EXPECT_FALSE(f.observe(0.025, dry, 0.99));
  EXPECT_TRUE(f.observe(0.050, dry, 0.99));  // first confirmed class
  EXPECT_EQ(f.condition(), RoadClass::kDry);
  EXPECT_DOUBLE_EQ(rec->mu, 1.0);
  EXPECT_FALSE(f.observe(0.075, dry, 0.99));  // no change
  EXPECT_FALSE(f.observe(0.100, wet, 0.5));   // not confident: ignored
  EXPECT_FALSE(f.observe(0.125, wet, 0.95));  // 1 of 2
  EXPECT_FALSE(f.observe(0.150, dry, 0.95));  // the current class breaks the count
  EXPECT_FALSE(f.observe(0.175, wet, 0.95));  // 1 of 2 again
  EXPECT_FALSE(f.observe(0.200, -1, 0.0));    // no class: neither confirms nor breaks
  EXPECT_TRUE(f.observe(0.225, wet, 0.95));   // confirmed
  EXPECT_EQ(f.condition(), RoadClass::kWet);
  EXPECT_DOUBLE_EQ(rec->mu, 0.6);
  EXPECT_DOUBLE_EQ(rec->sigma, 0.2);
  ASSERT_EQ(rec->times.size(), 2u);
  EXPECT_DOUBLE_EQ(rec->times[1], 0.225);
  EXPECT_EQ(f.informs(), 2);
  EXPECT_DOUBLE_EQ(f.update(Sample{0.3}).mu_max, 0.6);
  // A window without a class (status) never counts.
  wetness::WetnessEstimate w;
  w.t = 0.25;
  w.road_class = RoadClass::kPonding;
  w.confidence = 1.0;
  w.status = wetness::SignalStatus::kLowSpeed;
  EXPECT_FALSE(f.observe(w));
  EXPECT_FALSE(f.observe(w));
  EXPECT_EQ(f.condition(), RoadClass::kWet);
}

/// n samples at 1 kHz from t0 with acceleration ax; returns the time after the last.
double feed(fusion::FusedEstimator& f, double t0, int n, double ax) {
  for (int k = 0; k < n; ++k) {
    Sample s;
    s.t = t0 + 1e-3 * k;
    s.ax = ax;
    f.update(s);
  }
  return t0 + 1e-3 * n;
}

TEST(FusedEstimator, HoldRestatesThePriorUntilTheTyresAreExcited) {
  Recorder* rec = nullptr;
  fusion::FusedEstimator f = makeFused(&rec);  // prior wet 0.6, hold below 0.5, tau 0.2 s
  const int dry = static_cast<int>(RoadClass::kDry), wet = static_cast<int>(RoadClass::kWet),
            ponding = static_cast<int>(RoadClass::kPonding);
  const double g = f.options().hold.gravity;
  double t = feed(f, 0.0, 100, 0.0);
  EXPECT_FALSE(f.observe(t, wet, 0.99));
  EXPECT_TRUE(f.observe(t, wet, 0.99));  // confirmed: informs
  EXPECT_EQ(f.informs(), 1);
  // Unexcited (u = 0.2 of the prior): the estimate the inner drifted to is replaced by the prior.
  t = feed(f, t, 1000, 0.2 * g * 0.6);
  EXPECT_NEAR(f.excitation(), 0.2, 2e-3);  // 1 s = 5 tau of the low-pass
  EXPECT_FALSE(f.excited());
  rec->mu = 0.3;
  EXPECT_TRUE(f.observe(t, wet, 0.99));
  EXPECT_DOUBLE_EQ(rec->mu, 0.6);
  EXPECT_DOUBLE_EQ(rec->times.back(), t);
  EXPECT_EQ(f.restates(), 1);
  EXPECT_EQ(f.informs(), 1);
  // While held the answer is the prior, whatever the inner estimate, flagged as hold.
  rec->mu = 0.3;
  EXPECT_TRUE(f.holding());
  const Estimate held = f.update(Sample{t});
  EXPECT_DOUBLE_EQ(held.mu_max, 0.6);
  EXPECT_DOUBLE_EQ(held.mu_sigma, 0.2);
  EXPECT_EQ(held.status, EstimateStatus::kHold);
  // A not confident window of the same class does not restate.
  rec->mu = 0.3;
  EXPECT_FALSE(f.observe(t, wet, 0.5));
  EXPECT_DOUBLE_EQ(rec->mu, 0.3);
  // One spike of 500 m/s^2 is clipped at 2 g and low-passed: it does not open the hold.
  t = feed(f, t, 1, 500.0);
  t = feed(f, t, 10, 0.2 * g * 0.6);
  EXPECT_FALSE(f.excited());
  EXPECT_TRUE(f.observe(t, wet, 0.99));
  // Excited (u -> 0.8): from now on the data own the estimate, also when unexcited again.
  t = feed(f, t, 1000, 0.8 * g * 0.6);
  EXPECT_TRUE(f.excited());
  rec->mu = 0.45;
  EXPECT_FALSE(f.holding());
  EXPECT_DOUBLE_EQ(f.update(Sample{t}).mu_max, 0.45);
  EXPECT_FALSE(f.observe(t, wet, 0.99));
  t = feed(f, t, 2000, 0.0);
  EXPECT_LT(f.excitation(), 0.01);
  EXPECT_TRUE(f.excited());
  EXPECT_FALSE(f.observe(t, wet, 0.99));
  EXPECT_DOUBLE_EQ(rec->mu, 0.45);
  // A new condition starts unexcited again and its prior is held.
  EXPECT_FALSE(f.observe(t, ponding, 0.99));
  EXPECT_TRUE(f.observe(t, ponding, 0.99));
  EXPECT_FALSE(f.excited());
  rec->mu = 0.2;
  t = feed(f, t, 100, 0.0);
  EXPECT_TRUE(f.observe(t, ponding, 0.99));
  EXPECT_DOUBLE_EQ(rec->mu, 0.5);
  // Dry is not held by default (a dry-looking road can be oily): no restating.
  EXPECT_FALSE(f.observe(t, dry, 0.99));
  EXPECT_TRUE(f.observe(t, dry, 0.99));
  rec->mu = 0.4;
  t = feed(f, t, 100, 0.0);
  EXPECT_FALSE(f.observe(t, dry, 0.99));
  EXPECT_DOUBLE_EQ(rec->mu, 0.4);
  EXPECT_EQ(f.informs(), 3);
}

TEST(FusedEstimator, HoldCanBeSwitchedOffAndPerClass) {
  const int dry = static_cast<int>(RoadClass::kDry), wet = static_cast<int>(RoadClass::kWet);
  for (const bool off_by_threshold : {true, false}) {
    fusion::FusionOptions o;
    o.prior = {1.0, 0.8, 0.6, 0.5};
    if (off_by_threshold) {
      o.hold.below = 0.0;
    } else {
      o.hold.classes = {true, false, false, false};
    }
    Recorder* rec = nullptr;
    fusion::FusedEstimator f = makeFused(&rec, o);
    f.observe(0.0, wet, 0.99);
    EXPECT_TRUE(f.observe(0.0, wet, 0.99));
    rec->mu = 0.3;
    feed(f, 0.0, 100, 0.0);
    EXPECT_FALSE(f.observe(0.1, wet, 0.99));
    EXPECT_DOUBLE_EQ(rec->mu, 0.3);
    if (!off_by_threshold) {  // dry held instead
      f.observe(0.1, dry, 0.99);
      EXPECT_TRUE(f.observe(0.1, dry, 0.99));
      rec->mu = 0.3;
      EXPECT_TRUE(f.observe(0.2, dry, 0.99));
      EXPECT_DOUBLE_EQ(rec->mu, 1.0);
    }
  }
}

TEST(FusedEstimator, AChangeThatHardlyMovesThePriorIsNoNews) {
  // wet 0.6 and ponding 0.57 are 5 % apart (within min_prior_change 0.1): after the data took
  // over on a wet road, the classifier flipping to ponding neither re-informs nor re-holds.
  const int wet = static_cast<int>(RoadClass::kWet),
            ponding = static_cast<int>(RoadClass::kPonding),
            damp = static_cast<int>(RoadClass::kDamp);
  for (const double min_change : {0.1, 0.0}) {
    fusion::FusionOptions o;
    o.prior = {1.0, 0.8, 0.6, 0.57};
    o.min_prior_change = min_change;
    o.vote_windows = 1;
    Recorder* rec = nullptr;
    fusion::FusedEstimator f = makeFused(&rec, o);
    const double g = f.options().hold.gravity;
    f.observe(0.0, wet, 0.99);
    EXPECT_TRUE(f.observe(0.0, wet, 0.99));
    double t = feed(f, 0.0, 1000, 0.8 * g * 0.6);  // excited: the data own the estimate
    ASSERT_TRUE(f.excited());
    t = feed(f, t, 1000, 0.0);  // then a coasting phase, as at a sawtooth's turn
    rec->mu = 0.9;              // the data say the road is grippier than the class
    f.observe(t, ponding, 0.99);
    const bool informed = f.observe(t, ponding, 0.99);
    EXPECT_EQ(f.condition(), RoadClass::kPonding);
    t = feed(f, t, 100, 0.0);
    if (min_change > 0.0) {
      EXPECT_FALSE(informed);
      EXPECT_EQ(f.informs(), 1);
      EXPECT_EQ(f.relabels(), 1);
      EXPECT_EQ(f.priorClass(), RoadClass::kWet);
      EXPECT_TRUE(f.excited());
      EXPECT_FALSE(f.holding());
      EXPECT_FALSE(f.observe(t, ponding, 0.99));  // no restating either
      EXPECT_DOUBLE_EQ(rec->mu, 0.9);
      EXPECT_DOUBLE_EQ(f.update(Sample{t}).mu_max, 0.9);
      // A change that moves the prior (damp 0.8: +33 %) is news again.
      f.observe(t, damp, 0.99);
      EXPECT_TRUE(f.observe(t, damp, 0.99));
      EXPECT_DOUBLE_EQ(rec->mu, 0.8);
      EXPECT_EQ(f.priorClass(), RoadClass::kDamp);
      EXPECT_FALSE(f.excited());
    } else {  // every change informs: the estimate is pulled back to the class prior
      EXPECT_TRUE(informed);
      EXPECT_EQ(f.informs(), 2);
      EXPECT_DOUBLE_EQ(rec->mu, 0.57);
      EXPECT_TRUE(f.holding());
    }
  }
}

TEST(FusedEstimator, AChangeBetweenWaterClassesNeedsTheMajority) {
  // On a damp road the classifier says wet in about one window of four (neighbouring water
  // classes are confused): with the vote the condition stays damp, without it every pair of
  // wet windows is a change. Leaving dry stays fast (two windows).
  const int dry = static_cast<int>(RoadClass::kDry), damp = static_cast<int>(RoadClass::kDamp),
            wet = static_cast<int>(RoadClass::kWet);
  for (const int vote : {8, 1}) {
    fusion::FusionOptions o;
    o.prior = {1.3, 1.1, 0.85, 0.82};
    o.vote_windows = vote;
    Recorder* rec = nullptr;
    fusion::FusedEstimator f = makeFused(&rec, o);
    double t = 0.0;
    for (int i = 0; i < 8; ++i) f.observe(t += 0.025, dry, 0.99);
    f.observe(t += 0.025, damp, 0.99);
    EXPECT_TRUE(f.observe(t += 0.025, damp, 0.99));  // from dry: two windows
    EXPECT_EQ(f.condition(), RoadClass::kDamp);
    for (int cycle = 0; cycle < 10; ++cycle) {  // damp damp damp damp damp damp wet wet
      for (int i = 0; i < 6; ++i) f.observe(t += 0.025, damp, 0.99);
      f.observe(t += 0.025, wet, 0.99);
      f.observe(t += 0.025, wet, 0.99);
    }
    if (vote > 1) {
      EXPECT_EQ(f.condition(), RoadClass::kDamp);
      EXPECT_EQ(f.informs(), 2);  // dry, damp
      // A wet road that stays wet takes the majority within a few windows.
      int windows = 0;
      while (f.condition() != RoadClass::kWet && windows < 20) {
        f.observe(t += 0.025, wet, 0.99);
        ++windows;
      }
      EXPECT_EQ(f.condition(), RoadClass::kWet);
      EXPECT_LE(windows, 5);
    } else {
      EXPECT_EQ(f.condition(), RoadClass::kWet);
      EXPECT_EQ(f.informs(), 2 + 2 * 10 - 1);  // every flip back and forth
    }
  }
}

TEST(FusedEstimator, LeavingDryCountsTheWaterPosterior) {
  // On the first windows of a ponding patch the classifier can split the posterior between
  // ponding and wet (0.7 / 0.29) with dry at 0.01: off dry, water is the confident answer.
  const int dry = static_cast<int>(RoadClass::kDry), wet = static_cast<int>(RoadClass::kWet),
            ponding = static_cast<int>(RoadClass::kPonding);
  Recorder* rec = nullptr;
  fusion::FusedEstimator f = makeFused(&rec);
  f.observe(0.025, dry, 0.99);
  ASSERT_TRUE(f.observe(0.050, dry, 0.99));
  EXPECT_FALSE(f.observe(0.075, ponding, 0.7, 0.6));   // water not confident either
  EXPECT_FALSE(f.observe(0.100, ponding, 0.7, 0.99));  // 1 of 2
  EXPECT_TRUE(f.observe(0.125, ponding, 0.7, 0.99));   // confirmed on the water posterior
  EXPECT_EQ(f.condition(), RoadClass::kPonding);
  EXPECT_DOUBLE_EQ(rec->mu, 0.5);
  // Between water classes the class's own posterior counts, not the water posterior.
  EXPECT_FALSE(f.observe(0.150, wet, 0.7, 0.99));
  EXPECT_FALSE(f.observe(0.175, wet, 0.7, 0.99));
  EXPECT_EQ(f.condition(), RoadClass::kPonding);
  // Back to dry needs a confident dry window; the water posterior says nothing for it.
  EXPECT_FALSE(f.observe(0.200, dry, 0.7, 0.3));
  EXPECT_FALSE(f.observe(0.225, dry, 0.7, 0.3));
  EXPECT_EQ(f.condition(), RoadClass::kPonding);
  // Without the water posterior (a log without the column, NaN, or the three-argument form)
  // the class's own posterior decides, as before.
  Recorder* rec2 = nullptr;
  fusion::FusedEstimator g = makeFused(&rec2);
  g.observe(0.025, dry, 0.99);
  ASSERT_TRUE(g.observe(0.050, dry, 0.99));
  EXPECT_FALSE(g.observe(0.075, ponding, 0.7));
  EXPECT_FALSE(g.observe(0.100, ponding, 0.7, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(g.observe(0.125, ponding, 0.7));
  EXPECT_EQ(g.condition(), RoadClass::kDry);
}

TEST(FusedEstimator, ConfigReaderIsStrictAndNamesTheKey) {
  const EstimatorRegistry r = registry();
  const std::string good = tempPath("fused.yaml");
  std::ofstream(good)
      << "type: fused\nname: ekf+wet\ninner: ekf\n"
         "fusion: {prior: {dry: 1.1, wet: 0.6}, min_confidence: 0.8, sigma: 0.1, min_prior_change: "
         "0.2,\n"
         "  hold: {below: 0.4, tau_s: 0.5, classes: {dry: true, ponding: false}}}\n";
  auto est = r.buildFromFile(good);
  auto* f = dynamic_cast<fusion::FusedEstimator*>(est.get());
  ASSERT_NE(f, nullptr);
  EXPECT_DOUBLE_EQ(f->options().prior[0], 1.1);
  EXPECT_DOUBLE_EQ(f->options().prior[2], 0.6);
  EXPECT_DOUBLE_EQ(f->options().prior[1], fusion::FusionOptions{}.prior[1]);
  EXPECT_EQ(f->inner().name(), "ekf");
  EXPECT_DOUBLE_EQ(f->options().hold.below, 0.4);
  EXPECT_DOUBLE_EQ(f->options().min_prior_change, 0.2);
  EXPECT_DOUBLE_EQ(f->options().hold.tau_s, 0.5);
  EXPECT_TRUE(f->options().hold.classes[0]);
  EXPECT_TRUE(f->options().hold.classes[2]);  // default kept
  EXPECT_FALSE(f->options().hold.classes[3]);
  struct Case {
    const char* yaml;
    const char* key;
  };
  for (const Case& c :
       {Case{"type: fused\ninner: ekf\nfusion: {sigma: -1}\n", "fusion.sigma"},
        Case{"type: fused\ninner: ekf\nfusion: {prior: {slush: 1}}\n", "fusion.prior.slush"},
        Case{"type: fused\ninner: ekf\nfusion: {classifier: nope.yaml}\n", "fusion.classifier"},
        Case{"type: fused\ninner: no_such_estimator\n", "inner"},
        Case{"type: fused\nfusion: {}\n", "inner"},
        Case{"type: fused\ninner: {type: fused, inner: ekf}\n", "inner"},
        Case{"type: fused\ninner: ekf\nfusoin: {}\n", "fusoin"},
        Case{"type: fused\ninner: ekf\nfusion: {hold: {below: 1.5}}\n", "fusion.hold.below"},
        Case{"type: fused\ninner: ekf\nfusion: {min_prior_change: 1}\n", "fusion.min_prior_change"},
        Case{"type: fused\ninner: ekf\nfusion: {vote_windows: 0}\n", "fusion.vote_windows"},
        Case{"type: fused\ninner: ekf\nfusion: {hold: {tau_s: 0}}\n", "fusion.hold.tau_s"},
        Case{"type: fused\ninner: ekf\nfusion: {hold: {classes: {slush: true}}}\n",
             "fusion.hold.classes.slush"},
        Case{"type: fused\ninner: ekf\nfusion: {hold: {classes: {wet: 3}}}\n",
             "fusion.hold.classes.wet"},
        Case{"type: fused\ninner: ekf\nfusion: {hold: {bellow: 0.3}}\n", "fusion.hold.bellow"},
        Case{"type: fused\ninner: {type: ekf, options: {q_mu: -1}}\n", "inner.options.q_mu"}}) {
    const std::string path = tempPath("bad_fused.yaml");
    std::ofstream(path) << c.yaml;
    try {
      r.buildFromFile(path);
      ADD_FAILURE() << c.yaml << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.key), std::string::npos) << e.what();
    }
  }
}

/// The same samples through two estimators: every mu_max equal, or not.
bool sameEstimates(Estimator& a, Estimator& b) {
  bool same = true;
  for (int i = 0; i < 2000; ++i) {
    Sample s;
    s.t = 0.001 * i;
    s.ax = -4.0;
    s.omega1 = (20.0 - 4.0 * s.t) / 0.30;
    s.omega2 = (20.0 - 4.0 * s.t) / 0.31;
    s.T1 = 400.0;
    s.T2 = 0.0;
    const double ma = a.update(s).mu_max, mb = b.update(s).mu_max;
    EXPECT_TRUE(std::isfinite(ma) && std::isfinite(mb));
    if (ma != mb) same = false;
  }
  return same;
}

TEST(FusedEstimator, BuildContextBikeReachesTheInnerEstimator) {
  const EstimatorRegistry r = registry();
  const std::string touring = std::string(MOTOMU_DATA_DIR) + "/data/bikes/touring.yaml";
  const std::string sport = std::string(MOTOMU_DATA_DIR) + "/data/bikes/sport_tourer.yaml";
  auto config = [](const std::string& inner) {
    return ConfigMap(YAML::Load("{type: fused, inner: " + inner + "}"), "<test>");
  };
  BuildContext on_touring;
  on_touring.bike_file = touring;
  // The context's bike is the inner estimator's model bike ...
  auto by_context = r.build(config("ekf"), on_touring);
  auto by_config = r.build(config("{use: ekf, model: {bike: " + touring + "}}"));
  EXPECT_TRUE(sameEstimates(*by_context, *by_config));
  // ... which is not the default one ...
  auto by_default = r.build(config("ekf"));
  auto by_context2 = r.build(config("ekf"), on_touring);
  EXPECT_FALSE(sameEstimates(*by_default, *by_context2));
  // ... unless the config names a bike: that wins.
  auto named = r.build(config("{use: ekf, model: {bike: " + sport + "}}"), on_touring);
  auto by_default2 = r.build(config("ekf"));
  EXPECT_TRUE(sameEstimates(*named, *by_default2));
}

TEST(RoadSignal, WetPatchIsSeenAndOilIsNot) {
  const SurfaceRoad road(
      {{0.0, "asphalt", 0.0}, {3.0, "asphalt", 0.5}, {5.0, "oil", 0.0}, {7.0, "asphalt", 0.0}},
      builtinSurfaces());
  std::vector<double> t, v;
  for (int k = 0; k <= 9000; ++k) {
    t.push_back(1e-3 * k);
    v.push_back(20.0 + 2.0 * std::sin(0.5 * t.back()));
  }
  const wetness::WetnessModel model = wetness::WetnessModel::fromYamlFile(
      std::string(MOTOMU_DATA_DIR) + "/data/wetness/fender.yaml");
  const auto windows = classifyRun(road, t, v, model, 3);
  ASSERT_GT(windows.size(), 300u);  // 40 per second
  int wet_on_patch = 0, patch = 0, dry_elsewhere = 0, elsewhere = 0;
  for (const auto& w : windows) {
    const double start = w.t - model.analysis.window_s;  // the window lies fully in a segment
    if (start > 3.05 && w.t < 5.0) {
      ++patch;
      wet_on_patch += w.road_class == RoadClass::kWet;
    } else if ((start > 0.0 && w.t < 3.0) || (start > 5.3 && w.t < 9.0)) {
      ++elsewhere;
      dry_elsewhere += w.road_class == RoadClass::kDry;
    }
  }
  ASSERT_GT(patch, 50);
  EXPECT_GE(wet_on_patch, patch * 9 / 10);
  EXPECT_GE(dry_elsewhere, elsewhere * 85 / 100);
  EXPECT_THROW(classifyRun(SurfaceRoad(), t, v, model, 3), std::invalid_argument);
}

}  // namespace

namespace conformance {
ConformanceCase fusedCase() {
  ConformanceCase c;
  c.name = "fused_ekf";
  c.config_file = MOTOMU_TEST_DATA_DIR "/fusion/fused_ekf_inline.yaml";
  c.options_path = {"inner", "options"};
  c.build = [](const ConfigMap& config) { return registry().build(config); };
  c.bad_options = {{"q_mu", "-1"}, {"mu_lower", "2.0"}};
  return c;
}
INSTANTIATE_TEST_SUITE_P(Fused, EstimatorConformance, ::testing::Values(fusedCase()),
                         conformanceCaseName);
}  // namespace conformance
}  // namespace motomu
