/// @file test_aligned_estimator.cpp
/// AlignedEstimator with a recording inner estimator: a pass-through when nothing is aged, a
/// delayed wheel-speed frame placed at the sample it describes, the centred a_x average (a
/// ramp unchanged, a vibration averaged out, an implausible value handed on as logged), bad
/// times handed on, and the `type: aligned` reader's errors.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/wrappers/aligned_estimator.hpp"

namespace motomu {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Records the samples it gets; its estimate's mu_max counts them.
class Recorder final : public Estimator {
 public:
  explicit Recorder(std::vector<Sample>* seen) : seen_(seen) {}
  Estimate update(const Sample& s) override {
    seen_->push_back(s);
    Estimate e;
    e.t = s.t;
    e.mu_max = static_cast<double>(seen_->size());
    e.mu_sigma = 0.1;
    return e;
  }
  std::string_view name() const override { return "recorder"; }

 private:
  std::vector<Sample>* seen_;
};

/// 1 kHz samples: t = k ms, a_x = ax(k), wheel speeds only every `frame` samples (value k).
std::vector<Sample> samples(int n, int frame, double (*ax)(int)) {
  std::vector<Sample> out(n);
  for (int k = 0; k < n; ++k) {
    out[k].t = 1e-3 * k;
    out[k].ax = ax(k);
    out[k].T1 = -k;
    out[k].T2 = k;
    out[k].omega1 = k % frame == 0 ? k : kNaN;
    out[k].omega2 = k % frame == 0 ? k + 0.5 : kNaN;
  }
  return out;
}

double ramp(int k) { return 0.01 * k; }

TEST(AlignedEstimator, NothingAgedIsAPassThrough) {
  std::vector<Sample> seen;
  AlignedEstimator a(std::make_unique<Recorder>(&seen), AlignmentOptions{});
  const std::vector<Sample> in = samples(200, 1, ramp);
  for (const Sample& s : in) {
    const Estimate e = a.update(s);
    EXPECT_EQ(e.t, s.t);
  }
  ASSERT_EQ(seen.size(), in.size());
  for (std::size_t k = 0; k < in.size(); ++k) {
    EXPECT_EQ(seen[k].t, in[k].t);
    EXPECT_EQ(seen[k].ax, in[k].ax);
    EXPECT_EQ(seen[k].omega1, in[k].omega1);
    EXPECT_EQ(seen[k].omega2, in[k].omega2);
    EXPECT_EQ(seen[k].T1, in[k].T1);
  }
}

TEST(AlignedEstimator, AWheelSpeedFrameIsPlacedAtTheSampleItDescribes) {
  std::vector<Sample> seen;
  AlignmentOptions o;
  o.wheel_speed_age = 0.016;  // a 100 Hz frame: 10 ms latency + half the frame + 1 ms
  AlignedEstimator a(std::make_unique<Recorder>(&seen), o);
  const std::vector<Sample> in = samples(500, 10, ramp);
  for (const Sample& s : in) {
    const Estimate e = a.update(s);
    EXPECT_EQ(e.t, s.t);  // the answer at the sample's time, the inner one D behind
  }
  // Sample 0 at once, then sample j when sample j + 16 has arrived.
  ASSERT_EQ(seen.size(), in.size() - 16);
  for (std::size_t j = 1; j < seen.size(); ++j) {
    EXPECT_NEAR(seen[j].t, in[j].t, 1e-12);
    EXPECT_EQ(seen[j].ax, in[j].ax);  // no a_x window
    EXPECT_EQ(seen[j].T1, in[j].T1);
    const std::size_t arrival = j + 16;
    if (arrival % 10 == 0) {
      EXPECT_EQ(seen[j].omega1, static_cast<double>(arrival)) << j;
      EXPECT_EQ(seen[j].omega2, arrival + 0.5) << j;
    } else {
      EXPECT_TRUE(std::isnan(seen[j].omega1)) << j;
    }
  }
  // The frames of the first 16 ms describe times before sample 1: dropped (the one of sample
  // 0 stays with it).
  EXPECT_EQ(seen[0].omega1, 0.0);
  EXPECT_EQ(a.statistics().dropped, 2 * 1);
  EXPECT_EQ(a.statistics().placed, 2 * 48);
}

double rampAndVibration(int k) {
  // a period of exactly 21 samples: the 21-sample centred mean cancels it
  return 0.01 * k + 0.3 * std::sin(2.0 * 3.14159265358979323846 * k / 21.0);
}

TEST(AlignedEstimator, TheCentredAxMeanKeepsARampAndRemovesAVibration) {
  std::vector<Sample> seen;
  AlignmentOptions o;
  o.ax_window = 0.020;  // 21 samples, +-10 ms
  AlignedEstimator a(std::make_unique<Recorder>(&seen), o);
  std::vector<Sample> in = samples(300, 1, rampAndVibration);
  in[150].ax = 1e4;  // beyond ax_limit: left out of the means, handed on as logged
  in[200].ax = kNaN;
  for (const Sample& s : in) a.update(s);
  ASSERT_EQ(seen.size(), in.size() - 10);
  for (std::size_t j = 10; j < seen.size(); ++j) {
    if (j == 150) {
      EXPECT_EQ(seen[j].ax, 1e4);
    } else if (j == 200) {
      EXPECT_TRUE(std::isnan(seen[j].ax));
    } else if (std::abs(static_cast<int>(j) - 150) > 10 &&
               std::abs(static_cast<int>(j) - 200) > 10) {
      EXPECT_NEAR(seen[j].ax, ramp(static_cast<int>(j)), 1e-9) << j;
    } else {
      // a window holding the left-out sample: the ramp's mean without it, the vibration
      // nearly cancelled
      EXPECT_NEAR(seen[j].ax, ramp(static_cast<int>(j)), 0.03) << j;
    }
    EXPECT_EQ(seen[j].omega1, in[j].omega1);  // wheel speeds not aged
  }
}

TEST(AlignedEstimator, BadTimesAreNotHandedOnAndAGapFlushes) {
  std::vector<Sample> seen;
  AlignmentOptions o;
  o.wheel_speed_age = 0.005;
  AlignedEstimator a(std::make_unique<Recorder>(&seen), o);
  std::vector<Sample> in = samples(50, 1, ramp);
  in[20].t = kNaN;
  in[30].t = in[29].t;  // not increasing
  std::vector<Estimate> out;
  for (const Sample& s : in) out.push_back(a.update(s));
  for (const Sample& s : seen) EXPECT_TRUE(std::isfinite(s.t));
  EXPECT_EQ(out[20].status, EstimateStatus::kMissing);
  EXPECT_NE(out[20].detail.find("not finite"), std::string::npos);
  EXPECT_EQ(out[30].status, EstimateStatus::kMissing);
  EXPECT_EQ(out[30].mu_max, out[29].mu_max);  // the last answer
  EXPECT_EQ(seen.size(), in.size() - 2 - 5);  // the two bad ones not, the last 5 ms not yet
  // A gap longer than the lag: everything at once, the new sample included.
  Sample late = in.back();
  late.t += 1.0;
  a.update(late);
  EXPECT_EQ(seen.back().t, late.t);
  EXPECT_EQ(seen.size(), in.size() - 2 + 1);
  EXPECT_THROW(AlignedEstimator(nullptr, AlignmentOptions{}), std::invalid_argument);
  AlignmentOptions bad;
  bad.wheel_speed_age = -0.1;
  EXPECT_THROW(AlignedEstimator(std::make_unique<Recorder>(&seen), bad), std::invalid_argument);
}

TEST(AlignedEstimator, ALaggedTorqueIsInvertedExactly) {
  std::vector<Sample> seen;
  AlignmentOptions o;
  o.torque_lag_rear = 0.03;
  AlignedEstimator a(std::make_unique<Recorder>(&seen), o);
  // The wheel torque: a ramp, a drop to zero, a ramp; logged through the first-order lag.
  const double alpha = -std::expm1(-1e-3 / 0.03);
  double y = 0.0;
  std::vector<double> truth;
  for (int k = 0; k < 400; ++k) {
    const double t2 = k < 200 ? 2.0 * k : 0.5 * (k - 200);
    y = k == 0 ? t2 : y + alpha * (t2 - y);
    truth.push_back(t2);
    Sample s;
    s.t = 1e-3 * k;
    s.T1 = -50.0;
    s.T2 = y;
    s.ax = 0.0;
    s.omega1 = s.omega2 = 60.0;
    a.update(s);
  }
  ASSERT_EQ(seen.size(), 400u);
  for (std::size_t k = 0; k < seen.size(); ++k) {
    EXPECT_NEAR(seen[k].T2, truth[k], 1e-8 * (1.0 + std::abs(truth[k]))) << k;
    EXPECT_EQ(seen[k].T1, -50.0);  // no lag given for T1
  }
}

/// The InputError message of building `yaml` with a registry that knows `recorder`.
std::string buildError(const std::string& yaml) {
  static std::vector<Sample> sink;
  EstimatorRegistry r;
  r.add("recorder", [](const EstimatorModel&, const ConfigMap& options) {
    options.finish();
    return std::make_unique<Recorder>(&sink);
  });
  registerAlignedEstimator(r);
  try {
    r.build(ConfigMap(YAML::Load(yaml), "aligned.yaml"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(AlignedEstimator, ReaderNamesTheKeyOfABadValue) {
  EXPECT_EQ(buildError("{type: aligned, inner: {type: recorder}, alignment: {wheel_speed_age: "
                       "0.016, ax_window: 0.02}}"),
            "");
  EXPECT_NE(buildError("{type: aligned, inner: {type: recorder}, alignment: {wheel_speed_age: -1}}")
                .find("alignment.wheel_speed_age"),
            std::string::npos);
  EXPECT_NE(buildError("{type: aligned, inner: {type: recorder}, alignment: {ax_window: 2}}")
                .find("alignment.ax_window"),
            std::string::npos);
  EXPECT_NE(buildError("{type: aligned, inner: {type: recorder}, alignment: {latency: 0.01}}")
                .find("alignment.latency"),
            std::string::npos);
  EXPECT_NE(buildError("{type: aligned, alignment: {}}").find("inner"), std::string::npos);
  EXPECT_NE(buildError("{type: aligned, inner: {type: aligned, inner: {type: recorder}}, "
                       "alignment: {}}")
                .find("cannot be aligned itself"),
            std::string::npos);
}

}  // namespace
}  // namespace motomu
