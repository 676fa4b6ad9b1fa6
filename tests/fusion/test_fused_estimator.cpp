/// @file test_fused_estimator.cpp
/// The fusion wrapper: the change rule (confidence, confirmation, prior per class), the
/// config reader (strict, errors name the key), the conformance fixture on a fused EKF, and
/// the wetness signal beside a run (wet patch seen, oil not seen).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "estimator_conformance.hpp"
#include "motomu/ekf/register.hpp"
#include "motomu/fusion/fused_estimator.hpp"
#include "motomu/fusion/road_signal.hpp"
#include "motomu/models/error.hpp"
#include "motomu/models/surface.hpp"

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

std::string tempPath(const std::string& name) {
  return (fs::temp_directory_path() /
          ("motomu_test_fusion_" + std::to_string(static_cast<long>(::getpid())) + "_" + name))
      .string();
}

fusion::FusedEstimator makeFused(Recorder** rec, int confirm = 2) {
  auto inner = std::make_unique<Recorder>();
  *rec = inner.get();
  fusion::FusionOptions o;
  o.prior = {1.0, 0.8, 0.6, 0.5};
  o.min_confidence = 0.9;
  o.sigma = 0.2;
  o.confirm_windows = confirm;
  return fusion::FusedEstimator(std::move(inner), o,
                                wetness::WetnessModel::fromYamlFile(std::string(MOTOMU_DATA_DIR) +
                                                                    "/data/wetness/fender.yaml"));
}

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

TEST(FusedEstimator, ConfigReaderIsStrictAndNamesTheKey) {
  const EstimatorRegistry r = registry();
  const std::string good = tempPath("fused.yaml");
  std::ofstream(good) << "type: fused\nname: ekf+wet\ninner: ekf\n"
                         "fusion: {prior: {dry: 1.1, wet: 0.6}, min_confidence: 0.8, sigma: 0.1}\n";
  auto est = r.buildFromFile(good);
  auto* f = dynamic_cast<fusion::FusedEstimator*>(est.get());
  ASSERT_NE(f, nullptr);
  EXPECT_DOUBLE_EQ(f->options().prior[0], 1.1);
  EXPECT_DOUBLE_EQ(f->options().prior[2], 0.6);
  EXPECT_DOUBLE_EQ(f->options().prior[1], fusion::FusionOptions{}.prior[1]);
  EXPECT_EQ(f->inner().name(), "ekf");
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
  const auto windows = fusion::classifyRun(road, t, v, model, 3);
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
  EXPECT_THROW(fusion::classifyRun(SurfaceRoad(), t, v, model, 3), std::invalid_argument);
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
