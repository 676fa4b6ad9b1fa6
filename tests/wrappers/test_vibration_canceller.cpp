/// @file test_vibration_canceller.cpp
/// VibrationCanceller on a synthetic bike: a_x = torque ramps with steps + white noise + two
/// engine orders of a crank that turns engine_ratio times per wheel turn, the rear wheel speed
/// in 100 Hz frames while the bike accelerates. The orders go (known and found ratio), the slow
/// a_x stays, a torque step does not leak into the amplitudes (and would without the level
/// reset), nothing is removed where nothing rotates coherently or too slowly, bad a_x passes,
/// and the `alignment.vibration` reader's errors.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/wrappers/aligned_estimator.hpp"
#include "motomu/wrappers/vibration_canceller.hpp"

namespace motomu {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One synthetic run at 1 kHz.
struct SyntheticRun {
  std::vector<double> t, clean_ax, ax, omega2, T;  ///< omega2 NaN between frames
  std::vector<bool> step;                          ///< torque step before the sample
};

/// 2 s ramps of a_x (0 -> 4 m/s^2, then a step back to 0), noise 0.05, orders 1 and 2 with
/// amplitudes a1, a2 of the crank angle ratio x wheel angle; the wheel speeds up from 60 rad/s
/// at 0.5 rad/s^2 and is sent every 10 ms (the frame's mean speed at its centre).
SyntheticRun makeRun(double seconds, double ratio, double a1, double a2, unsigned seed,
                     double wheel0 = 60.0, double shift_time = 1e9, double ratio_after = 0.0) {
  SyntheticRun r;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.05);
  const int n = static_cast<int>(seconds * 1000.0);
  double psi = 0.0;    // wheel angle
  double crank = 0.0;  // crank angle (ratio x wheel angle while in one gear)
  for (int k = 0; k < n; ++k) {
    const double t = 1e-3 * k;
    const double w = wheel0 + 0.5 * t;
    if (k > 0) {
      const double dpsi = 1e-3 * (wheel0 + 0.5 * (t - 0.5e-3));  // exact integral over the step
      psi += dpsi;
      crank += (t < shift_time ? ratio : ratio_after) * dpsi;
    }
    const double phase = std::fmod(t, 2.0);
    const double slow = 2.0 * phase;  // 4 m/s^2 at the end of each 2 s ramp
    r.t.push_back(t);
    r.clean_ax.push_back(slow + noise(rng));
    r.ax.push_back(r.clean_ax.back() + a1 * std::sin(crank + 0.7) +
                   a2 * std::sin(2.0 * crank + 2.1));
    r.omega2.push_back(k % 10 == 0 ? w : kNaN);
    r.T.push_back(100.0 * slow);
    r.step.push_back(k > 0 && k % 2000 == 0);
  }
  return r;
}

VibrationOptions orders12(double ratio) {
  VibrationOptions o;
  o.orders = {1.0, 2.0};
  o.engine_ratio = ratio;
  return o;
}

/// RMS of (output - clean a_x) over [from, to) s.
double residual(const SyntheticRun& r, const std::vector<double>& out, double from, double to) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    if (r.t[k] < from || r.t[k] >= to) continue;
    sum += (out[k] - r.clean_ax[k]) * (out[k] - r.clean_ax[k]);
    ++n;
  }
  return std::sqrt(sum / n);
}

std::vector<double> filtered(VibrationCanceller& c, const SyntheticRun& r, bool tell_steps = true) {
  std::vector<double> out;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    out.push_back(c.filter(r.t[k], r.ax[k], r.omega2[k], tell_steps && r.step[k], 50.0));
  }
  return out;
}

TEST(VibrationCanceller, AKnownRatioRemovesTheOrdersAndKeepsTheSlowAx) {
  const SyntheticRun r = makeRun(10.0, 5.4, 0.1, 0.3, 1);
  VibrationCanceller c(orders12(5.4));
  const std::vector<double> out = filtered(c, r);
  const double vibration = std::sqrt(0.5 * (0.1 * 0.1 + 0.3 * 0.3));  // 0.224
  EXPECT_GT(residual(r, r.ax, 2.0, 10.0), 0.9 * vibration);           // what the input carries
  EXPECT_LT(residual(r, out, 2.0, 10.0), 0.1 * vibration);
  EXPECT_NEAR(c.amplitude(0), 0.1, 0.01);
  EXPECT_NEAR(c.amplitude(1), 0.3, 0.01);
  EXPECT_EQ(c.amplitude(2), 0.0);  // no third order
  // The slow a_x (50 ms means) passes: mean difference to the clean a_x within 0.01 m/s^2.
  for (int block = 40; block < 200; ++block) {
    double d = 0.0;
    for (int k = 50 * block; k < 50 * block + 50; ++k) d += out[k] - r.clean_ax[k];
    EXPECT_LT(std::abs(d / 50.0), 0.01) << "block at " << 0.05 * block << " s";
  }
}

TEST(VibrationCanceller, AnUnknownRatioIsFoundFromTheData) {
  for (const double ratio : {4.6, 5.4, 11.3}) {
    const SyntheticRun r = makeRun(10.0, ratio, 0.1, 0.3, 2);
    VibrationCanceller c(orders12(0.0));
    std::vector<double> out;
    double coarse = 0.0, at_window_end = -1.0;
    for (std::size_t k = 0; k < r.t.size(); ++k) {
      out.push_back(c.filter(r.t[k], r.ax[k], r.omega2[k], r.step[k], 50.0));
      if (r.t[k] < 3.0) coarse = c.ratio();
      if (k == 1005) at_window_end = c.ratio();
    }
    // The search is spread over the samples after its window: not done 5 ms after it.
    EXPECT_EQ(at_window_end, 0.0) << ratio;
    // The first search (1 s of data) within 0.2 %, the refined one (4 s) within 0.03 %.
    EXPECT_NEAR(coarse, ratio, 2e-3 * ratio) << ratio;
    EXPECT_NEAR(c.ratio(), ratio, 3e-4 * ratio) << ratio;
    // During the first search window the a_x passes as logged.
    for (int k = 0; k < 900; ++k) ASSERT_EQ(out[k], r.ax[k]) << k;
    // Cancelled after the first search, and again after the refinement's restart.
    EXPECT_LT(residual(r, out, 2.5, 4.0), 0.2 * 0.224) << ratio;
    EXPECT_LT(residual(r, out, 6.0, 10.0), 0.1 * 0.224) << ratio;
  }
}

TEST(VibrationCanceller, AnotherGearIsFoundAgain) {
  // 5.4 (4th gear) for 8 s, then 4.6 (5th): the kept ratio explains nothing any more, it is
  // given up, and the new one is found and refined.
  const SyntheticRun r = makeRun(24.0, 5.4, 0.1, 0.3, 9, 60.0, 8.0, 4.6);
  VibrationCanceller c(orders12(0.0));
  std::vector<double> out;
  double before = 0.0;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    out.push_back(c.filter(r.t[k], r.ax[k], r.omega2[k], r.step[k], 50.0));
    if (r.t[k] < 8.0) before = c.ratio();
  }
  EXPECT_NEAR(before, 5.4, 3e-4 * 5.4);
  EXPECT_NEAR(c.ratio(), 4.6, 3e-4 * 4.6);
  EXPECT_LT(residual(r, out, 6.0, 8.0), 0.1 * 0.224);
  EXPECT_LT(residual(r, out, 20.0, 24.0), 0.1 * 0.224);
  // A configured ratio is kept: after the shift the a_x is no longer cleaned.
  VibrationCanceller fixed(orders12(5.4));
  const std::vector<double> kept = filtered(fixed, r);
  EXPECT_EQ(fixed.ratio(), 5.4);
  EXPECT_GT(residual(r, kept, 20.0, 24.0), 0.8 * 0.224);
}

TEST(VibrationCanceller, ATorqueStepDoesNotLeakIntoTheAmplitudes) {
  // One strong step of a_x at 2 s (4 -> 0 m/s^2): with the level reset the residual after it
  // stays at the noise-free level; without it the step leaks into the amplitudes.
  const SyntheticRun r = makeRun(3.0, 5.4, 0.1, 0.3, 3);
  VibrationCanceller told(orders12(5.4)), untold(orders12(5.4));
  const std::vector<double> a = filtered(told, r, true), b = filtered(untold, r, false);
  const double with_reset = residual(r, a, 2.0, 2.5), without = residual(r, b, 2.0, 2.5);
  EXPECT_LT(with_reset, 0.02);
  EXPECT_GT(without, 2.0 * with_reset);
}

TEST(VibrationCanceller, NothingCoherentOrTooSlowIsLeftAlone) {
  // No vibration at all: the search finds no ratio and the output is the input.
  {
    const SyntheticRun r = makeRun(10.0, 5.4, 0.0, 0.0, 4);
    VibrationCanceller c(orders12(0.0));
    const std::vector<double> out = filtered(c, r);
    EXPECT_EQ(c.ratio(), 0.0);
    for (std::size_t k = 0; k < out.size(); ++k) ASSERT_EQ(out[k], r.ax[k]) << k;
  }
  // A wheel at 2 rad/s: order 1 at 1.7 Hz, below min_frequency: passed as logged.
  {
    const SyntheticRun r = makeRun(3.0, 5.4, 0.1, 0.3, 5, 2.0);
    VibrationCanceller c(orders12(5.4));
    const std::vector<double> out = filtered(c, r);
    for (std::size_t k = 0; k < out.size(); ++k) ASSERT_EQ(out[k], r.ax[k]) << k;
    EXPECT_FALSE(c.active());
  }
  // No wheel speed at all: passed as logged.
  {
    SyntheticRun r = makeRun(1.0, 5.4, 0.1, 0.3, 6);
    for (double& w : r.omega2) w = kNaN;
    VibrationCanceller c(orders12(5.4));
    const std::vector<double> out = filtered(c, r);
    for (std::size_t k = 0; k < out.size(); ++k) ASSERT_EQ(out[k], r.ax[k]) << k;
  }
}

TEST(VibrationCanceller, BadAxAndBadTimesPassAsGiven) {
  const SyntheticRun r = makeRun(3.0, 5.4, 0.1, 0.3, 7);
  VibrationCanceller c(orders12(5.4));
  std::vector<double> out = filtered(c, r);
  const double t = r.t.back() + 1e-3;
  EXPECT_TRUE(std::isnan(c.filter(t, kNaN, kNaN, false, 50.0)));
  EXPECT_EQ(c.filter(t + 1e-3, 80.0, kNaN, false, 50.0), 80.0);  // beyond ax_limit
  EXPECT_EQ(c.filter(t, 1.5, kNaN, false, 50.0), 1.5);           // time not increasing
  EXPECT_EQ(c.filter(kNaN, 1.5, kNaN, false, 50.0), 1.5);
  // The fit is unharmed: the next samples are still cleaned.
  EXPECT_NEAR(c.amplitude(1), 0.3, 0.01);
}

TEST(VibrationCanceller, OptionsOutsideTheirRangesThrow) {
  const auto bad = [](auto change) {
    VibrationOptions o = orders12(5.4);
    change(o);
    return std::string([&] {
      try {
        VibrationCanceller c(o);
      } catch (const std::invalid_argument& e) {
        return std::string(e.what());
      }
      return std::string();
    }());
  };
  EXPECT_EQ(bad([](VibrationOptions&) {}), "");
  EXPECT_NE(bad([](VibrationOptions& o) { o.orders = {1, 2, 3, 4, 5}; }), "");
  EXPECT_NE(bad([](VibrationOptions& o) { o.orders = {0.0}; }), "");
  EXPECT_NE(bad([](VibrationOptions& o) { o.engine_ratio = -1; }), "");
  EXPECT_NE(bad([](VibrationOptions& o) { o.ratio_max = 2.0; }), "");
  EXPECT_NE(bad([](VibrationOptions& o) { o.time_constant = 0.0; }), "");
  EXPECT_NE(bad([](VibrationOptions& o) { o.min_frequency = kNaN; }), "");
  EXPECT_NE(bad([](VibrationOptions& o) { o.max_speed_age = 0.0; }), "");
  EXPECT_NE(bad([](VibrationOptions& o) { o.detection = 1.0; }), "");
  EXPECT_NE(bad([](VibrationOptions& o) { o.search_window = 0.0; }), "");
}

/// Records the a_x it gets.
class AxRecorder final : public Estimator {
 public:
  explicit AxRecorder(std::vector<double>* seen) : seen_(seen) {}
  Estimate update(const Sample& s) override {
    seen_->push_back(s.ax);
    Estimate e;
    e.t = s.t;
    e.mu_max = 1.0;
    e.mu_sigma = 0.1;
    return e;
  }
  std::string_view name() const override { return "recorder"; }

 private:
  std::vector<double>* seen_;
};

std::vector<double> sink;

std::unique_ptr<Estimator> build(const std::string& yaml) {
  EstimatorRegistry r;
  r.add("recorder", [](const EstimatorModel&, const ConfigMap& options) {
    options.finish();
    return std::make_unique<AxRecorder>(&sink);
  });
  registerAlignedEstimator(r);
  return r.build(ConfigMap(YAML::Load(yaml), "aligned.yaml"));
}

std::string buildError(const std::string& yaml) {
  try {
    build(yaml);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(VibrationCanceller, TheAlignedEstimatorHandsOnTheCleanedAx) {
  sink.clear();
  std::unique_ptr<Estimator> a =
      build("{type: aligned, inner: {type: recorder}, alignment: {vibration: {orders: [1, 2]}}}");
  const SyntheticRun r = makeRun(8.0, 5.4, 0.1, 0.3, 8);
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    Sample s;
    s.t = r.t[k];
    s.ax = r.ax[k];
    s.T2 = r.T[k];
    s.omega1 = r.omega2[k];
    s.omega2 = r.omega2[k];
    a->update(s);
  }
  ASSERT_EQ(sink.size(), r.t.size());
  EXPECT_GT(residual(r, r.ax, 6.0, 8.0), 0.2);
  EXPECT_LT(residual(r, sink, 6.0, 8.0), 0.1 * 0.224);
  const auto& aligned = dynamic_cast<const AlignedEstimator&>(*a);
  EXPECT_NEAR(aligned.canceller().ratio(), 5.4, 2e-3);
}

TEST(VibrationCanceller, ReaderNamesTheKeyOfABadValue) {
  const std::string head = "{type: aligned, inner: {type: recorder}, alignment: {vibration: ";
  EXPECT_EQ(buildError(head + "{orders: [1, 2], engine_ratio: 5.4, time_constant: 1}}}"), "");
  EXPECT_EQ(buildError(head + "{orders: [2], engine_ratio: auto}}}"), "");
  EXPECT_NE(buildError(head + "{engine_ratio: 5.4}}}").find("alignment.vibration.orders"),
            std::string::npos);
  EXPECT_NE(buildError(head + "{orders: []}}}").find("alignment.vibration.orders"),
            std::string::npos);
  EXPECT_NE(buildError(head + "{orders: [1, 2, 3, 4, 5]}}}").find("alignment.vibration.orders"),
            std::string::npos);
  EXPECT_NE(buildError(head + "{orders: [1, -2]}}}").find("alignment.vibration.orders[1]"),
            std::string::npos);
  EXPECT_NE(buildError(head + "{orders: [1], engine_ratio: fast}}}")
                .find("alignment.vibration.engine_ratio"),
            std::string::npos);
  EXPECT_NE(buildError(head + "{orders: [1], engine_ratio: 60}}}")
                .find("alignment.vibration.engine_ratio"),
            std::string::npos);
  EXPECT_NE(buildError(head + "{orders: [1], ratio_min: 8, ratio_max: 6}}}")
                .find("alignment.vibration.ratio_max"),
            std::string::npos);
  EXPECT_NE(buildError(head + "{orders: [1], gear: 4}}}").find("alignment.vibration.gear"),
            std::string::npos);
}

}  // namespace
}  // namespace motomu
