/// @file test_two_timescale.cpp
/// The slow estimator (slow_parameters.hpp) and the two-timescale wrapper (two_timescale.hpp):
/// k_1, k_2 and the a_x offset recovered on simulated logs with known answers, a friction step
/// inside the window that leaves k where it was, a consistent covariance (NEES over seeds on
/// logs of the estimator's own model), a robust process loss whose derivatives match finite
/// differences and whose default is the quadratic, Estimator::setSlowParameters of the joint
/// EKF and the MHE, the fast part seeing only past samples, strict options, and the shared
/// conformance fixture.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "../common/derivative_check.hpp"
#include "cli_runner.hpp"
#include "estimator_conformance.hpp"
#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/ekf/friction_ekf.hpp"
#include "motomu/ekf/register.hpp"
#include "motomu/mhe/mhe.hpp"
#include "motomu/mhe/motorcycle_model.hpp"
#include "motomu/mhe/register.hpp"
#include "motomu/mhe/slow_parameters.hpp"
#include "motomu/mhe/two_timescale.hpp"
#include "motomu/mhe/window_nlp.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"

namespace motomu {

namespace {

const EstimatorRegistry& registry() {
  static const EstimatorRegistry r = [] {
    EstimatorRegistry reg;
    ekf::registerEstimators(reg);
    mhe::registerEstimators(reg);
    mhe::registerTwoTimescaleEstimator(reg);
    return reg;
  }();
  return r;
}

/// The fitted simplified MF (the model of ekf-fitted and mhe-fitted).
const EstimatorModel& fittedModel() {
  static const EstimatorModel m =
      EstimatorModel::fromConfig(ConfigMap(YAML::Load("{simplified_mf_file: " MOTOMU_DATA_DIR
                                                      "/data/tyres/simplified_sport_tourer.yaml}"),
                                           "<test>"));
  return m;
}

/// paper_sawtooth shortened, with per-tyre LKX, an a_x bias and a friction schedule.
SimulationResult simulatePlant(double duration, double lkx_front, double lkx_rear, double ax_bias,
                               const std::vector<FrictionStep>& friction, std::uint64_t seed,
                               double excitation = 0.8) {
  Scenario sc = Scenario::fromYamlFile(std::string(MOTOMU_DATA_DIR) +
                                       "/benchmarks/scenarios/paper_sawtooth.yaml");
  sc.duration = duration;
  sc.setTyreScaling("front", "LKX", lkx_front);
  sc.setTyreScaling("rear", "LKX", lkx_rear);
  sc.sensors.bias.ax = ax_bias;
  sc.friction = friction;
  sc.seed = seed;
  sc.setExcitation(excitation);
  sc.validate();
  return simulate(sc);
}

mhe::SlowParameterOptions slowOptions(const std::string& yaml) {
  return mhe::SlowParameterOptions::fromConfig(ConfigMap(YAML::Load(yaml), "<slow>"));
}

/// The estimates after each solve of `slow` over `samples`.
std::vector<mhe::SlowParameterEstimate> runSlow(mhe::SlowParameterEstimator* slow,
                                                const std::vector<Sample>& samples) {
  std::vector<mhe::SlowParameterEstimate> out;
  for (const Sample& s : samples) {
    if (slow->update(s) && slow->latest().available) out.push_back(slow->latest());
  }
  return out;
}

TEST(SlowParameters, RecoversPerTyreStiffnessAndTheAccelerometerOffset) {
  // The plant's front tyre 15 % softer, the rear 15 % stiffer than the .tir files, an a_x
  // offset of 0.2 m/s^2: after 24 s the slow estimate is within 3 % and 0.05 m/s^2.
  const SimulationResult sim = simulatePlant(24.0, 0.85, 1.15, 0.2, {{0.0, 1.0}}, 5);
  mhe::SlowParameterEstimator slow(
      fittedModel(),
      slowOptions("{window_s: 12, period_s: 4, ax_offset: {mode: estimate, sigma0: 0.3}}"));
  const auto est = runSlow(&slow, sim.log.samples);
  ASSERT_GE(est.size(), 4u);
  const mhe::SlowParameterEstimate& e = est.back();
  EXPECT_NEAR(e.parameters.value[SlowParameters::kStiffnessFront] / 0.85, 1.0, 0.03);
  EXPECT_NEAR(e.parameters.value[SlowParameters::kStiffnessRear] / 1.15, 1.0, 0.03);
  EXPECT_NEAR(e.parameters.value[SlowParameters::kAxOffset], 0.2, 0.05);
  EXPECT_TRUE(e.parameters.given[SlowParameters::kAxOffset]);
  EXPECT_FALSE(e.parameters.given[SlowParameters::kRadiusScale]);
  for (int j : {0, 1, 2}) {
    EXPECT_GT(e.sigma[j], 0.0);
    EXPECT_LT(e.sigma[j], 0.02);
  }
  EXPECT_EQ(slow.statistics().failures, 0);
  // Every solve's covariance is exactly symmetric (symmetrised through a temporary).
  constexpr int K = SlowParameters::kCount;
  for (const mhe::SlowParameterEstimate& s : est) {
    for (int i = 0; i < K; ++i) {
      for (int j = 0; j < i; ++j) EXPECT_EQ(s.covariance[i * K + j], s.covariance[j * K + i]);
    }
  }
}

TEST(SlowParameters, WheelSpeedsOnlyEveryTenthSampleAreMissingMeasurementsNotGaps) {
  // A CAN bus's wheel speeds: one frame every 10 ms, NaN between (the aligned wrapper's
  // samples on a production bike). The segment must not end at each missing speed: the
  // estimate still learns both tyres. A speed missing for longer than max_gap ends it.
  const SimulationResult sim = simulatePlant(24.0, 0.85, 1.15, 0.0, {{0.0, 1.0}}, 5);
  std::vector<Sample> can = sim.log.samples;
  for (std::size_t i = 0; i < can.size(); ++i) {
    if (i % 10 != 0) can[i].omega1 = can[i].omega2 = std::numeric_limits<double>::quiet_NaN();
  }
  mhe::SlowParameterEstimator slow(fittedModel(), slowOptions("{window_s: 12, period_s: 4}"));
  const auto est = runSlow(&slow, can);
  ASSERT_GE(est.size(), 4u);
  EXPECT_EQ(slow.statistics().segments, 1);
  EXPECT_NEAR(est.back().parameters.value[SlowParameters::kStiffnessFront] / 0.85, 1.0, 0.03);
  EXPECT_NEAR(est.back().parameters.value[SlowParameters::kStiffnessRear] / 1.15, 1.0, 0.03);
  // Wheel speeds lost for 0.2 s (> max_gap 0.05 s) at 10 s: a second segment.
  for (Sample& s : can) {
    if (s.t > 10.0 && s.t < 10.2) s.omega1 = s.omega2 = std::numeric_limits<double>::quiet_NaN();
  }
  mhe::SlowParameterEstimator broken(fittedModel(), slowOptions("{window_s: 12, period_s: 4}"));
  runSlow(&broken, can);
  EXPECT_EQ(broken.statistics().segments, 2);
}

TEST(SlowParameters, AFrictionStepInsideTheWindowLeavesTheStiffness) {
  // mu_max 1.0 -> 0.4 at 14 s; the solves at 14 s (before) and while the step lies inside the
  // 10 s window agree to 1 %: the Huber increments of mu_max keep the step a step.
  const SimulationResult sim = simulatePlant(24.0, 1.0, 1.0, 0.0, {{0.0, 1.0}, {14.0, 0.4}}, 7);
  mhe::SlowParameterEstimator slow(fittedModel(), slowOptions("{window_s: 10, period_s: 2}"));
  const auto est = runSlow(&slow, sim.log.samples);
  const mhe::SlowParameterEstimate* before = nullptr;
  int after = 0;
  for (const auto& e : est) {
    if (std::abs(e.t - 14.0) < 0.06) before = &e;
    if (before && e.t > 14.5 && e.t - e.span_s < 14.0) {
      ++after;
      for (int i = 0; i < 2; ++i) {
        EXPECT_NEAR(e.parameters.value[i] / before->parameters.value[i], 1.0, 0.01)
            << "k" << i + 1 << " at t = " << e.t;
      }
    }
  }
  ASSERT_NE(before, nullptr);
  EXPECT_GE(after, 4);
}

/// A log of the slow estimator's own model (the shared friction model with the fitted MF):
/// a drive/brake torque sawtooth at about 20 m/s, constant mu_max, the stiffness scales k_1,
/// k_2 (both k_after from t_switch on; each drifting by k_rate per second), white noise of the estimator's sigmas on a_x and the wheel speeds, and the process
/// noise of its q densities on v_x and the wheel speeds at its node times (the estimator
/// integrates deterministically between nodes).
std::vector<Sample> ownModelLog(double k1, double k2, double mu, double duration,
                                const mhe::SlowParameterOptions& o, std::mt19937* rng,
                                double t_switch = std::numeric_limits<double>::infinity(),
                                double k_after = 1.0, double k_rate = 0.0) {
  const FrictionModel fm(fittedModel(), o.modelSettings());
  std::normal_distribution<double> n01(0.0, 1.0);
  const double h = 1e-3;
  const int kNodeSamples = static_cast<int>(std::lround(1.0 / (o.rate * h)));
  PlantState<double> x;
  x << 20.0, 20.0 / fittedModel().bike.radius_front, 20.0 / fittedModel().bike.radius_rear;
  const ModelParameters<double> before = modelParameters<double>(mu, k1, k2);
  const ModelParameters<double> after = modelParameters<double>(mu, k_after, k_after);
  std::vector<Sample> out;
  double ax_prev = 0.0;
  for (int j = 0; j * h < duration; ++j) {
    const double t = j * h, phase = std::fmod(t, 4.0);
    ModelParameters<double> theta = t < t_switch ? before : after;
    if (k_rate != 0.0)
      theta = t < t_switch
                  ? modelParameters<double>(mu, k1 + k_rate * t, k2 + k_rate * t)
                  : modelParameters<double>(mu, k_after + k_rate * t, k_after + k_rate * t);
    WheelTorques u;
    // 1 s drive ramp up and down, then 1 s brake ramp up and down, 1 s coasting each.
    if (phase < 1.0) u.rear = 500.0 * (1.0 - std::abs(2.0 * phase - 1.0)) + 60.0;
    if (phase >= 2.0 && phase < 3.0) u.front = -400.0 * (1.0 - std::abs(2.0 * (phase - 2.0) - 1.0));
    if (phase >= 1.0 && phase < 2.0) u.rear = 60.0;  // about the drag
    const OperatingPoint op = fm.operatingPoint(ax_prev, x(kVx));
    const PlantState<double> dx = fm.derivative<double>(x, theta, u, op);
    Sample s;
    s.t = t;
    s.T1 = u.front;
    s.T2 = u.rear;
    s.ax = dx(kVx) + o.sigma_ax * n01(*rng);
    s.omega1 = x(kOmega1) + o.sigma_omega1 * n01(*rng);
    s.omega2 = x(kOmega2) + o.sigma_omega2 * n01(*rng);
    out.push_back(s);
    ax_prev = dx(kVx);
    x = fm.step<double>(x, theta, u, op, h, fm.substeps(h, fm.slipRate(op, x(kVx), k1, k2)), &dx);
    if ((j + 1) % kNodeSamples == 0) {  // the process noise at the window's nodes, as modelled
      const double dt = kNodeSamples * h;
      x(kVx) += std::sqrt(o.q_vx * dt) * n01(*rng);
      x(kOmega1) += std::sqrt(o.q_omega * dt) * n01(*rng);
      x(kOmega2) += std::sqrt(o.q_omega * dt) * n01(*rng);
    }
  }
  return out;
}

TEST(SlowParameters, FrictionStepsAsChangePointsKeepTheStiffnessAtLowExcitation) {
  // At e = 0.6 a friction step 1.0 -> 0.4 inside the window moves k (the Huber increment still
  // costs, and k can take part of the step); with the fast estimate's step as a change point
  // (here the plant's mu_max 0.2 s late, a fast estimator that has seen the step) the window
  // takes it in mu_max, and every solve with the step inside stays within 1 % of the solve
  // before it, closer than without.
  const SimulationResult sim =
      simulatePlant(24.0, 1.0, 1.0, 0.0, {{0.0, 1.0}, {14.0, 0.4}}, 7, 0.6);
  const std::string base = "{window_s: 10, period_s: 2";
  const auto largestMove = [&](const std::string& yaml, bool fast_steps) {
    mhe::SlowParameterEstimator slow(fittedModel(), slowOptions(yaml));
    const auto& samples = sim.log.samples;
    const auto& truth = sim.log.truth;
    std::optional<mhe::SlowParameterEstimate> before;
    double largest = 0.0;
    int after = 0;
    for (std::size_t j = 0; j < samples.size(); ++j) {
      const std::size_t late = j >= 200 ? j - 200 : 0;
      const double fast_mu =
          fast_steps ? truth[late].mu_max : std::numeric_limits<double>::quiet_NaN();
      if (!slow.update(samples[j], fast_mu) || !slow.latest().available) continue;
      const mhe::SlowParameterEstimate& e = slow.latest();
      if (std::abs(e.t - 14.0) < 0.06) before = e;
      if (before && e.t > 14.5 && e.t - e.span_s < 14.0) {
        ++after;
        for (int i = 0; i < 2; ++i) {
          largest = std::max(largest,
                             std::abs(e.parameters.value[i] / before->parameters.value[i] - 1.0));
        }
      }
    }
    EXPECT_TRUE(before.has_value());
    EXPECT_GE(after, 4);
    return largest;
  };
  const double plain = largestMove(base + "}", false);
  const double unknown = largestMove(base + ", mu_change_threshold: 0.15}", false);
  const double known = largestMove(base + ", mu_change_threshold: 0.15}", true);
  std::printf("largest move of k: %.4f plain, %.4f change points unknown, %.4f known\n", plain,
              unknown, known);
  EXPECT_EQ(unknown, plain);  // no fast estimate, no change point
  EXPECT_LT(known, 0.01);
  EXPECT_LT(known, 0.5 * plain);
}

TEST(SlowParameters, CovarianceIsConsistentOnItsOwnModel) {
  // k_1, k_2 drawn from the prior N(1, sigma0^2); NEES of the final estimate summed over the
  // seeds against the two-sided 95 % band of chi^2 with 2 x seeds degrees of freedom.
  const std::string yaml =
      "{window_s: 8, period_s: 8, min_window_s: 8, sigma_ax: 0.1, sigma_omega1: 0.05, "
      "sigma_omega2: 0.05, q_vx: 1.0e-3, q_omega: 1.0e-2, mu_huber_delta: 0, "
      "slip_stiffness: {sigma0: 0.1}}";
  const mhe::SlowParameterOptions o = slowOptions(yaml);
  std::mt19937 rng(2024);
  std::normal_distribution<double> n01(0.0, 1.0);
  constexpr int kSeeds = 40;
  double nees = 0.0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    const double k1 = 1.0 + 0.1 * n01(rng), k2 = 1.0 + 0.1 * n01(rng);
    const std::vector<Sample> log = ownModelLog(k1, k2, 0.9, 8.01, o, &rng);
    mhe::SlowParameterEstimator slow(fittedModel(), o);
    const auto est = runSlow(&slow, log);
    ASSERT_EQ(est.size(), 1u) << "seed " << seed << ": " << slow.statistics().solves << " solves, "
                              << slow.statistics().segments << " segments, "
                              << slow.statistics().last_status << ", last t " << log.back().t
                              << ", v " << log.back().omega1 * fittedModel().bike.radius_front;
    const mhe::SlowParameterEstimate& e = est.back();
    Eigen::Matrix2d p;
    p << e.covariance[0], e.covariance[1], e.covariance[SlowParameters::kCount],
        e.covariance[SlowParameters::kCount + 1];
    const Eigen::Vector2d err(e.parameters.value[0] - k1, e.parameters.value[1] - k2);
    nees += err.dot(p.llt().solve(err));
  }
  std::printf("NEES %.3f\n", nees);
  // chi^2(2 kSeeds) = chi^2(80): 2.5 % and 97.5 % quantiles.
  static_assert(kSeeds == 40, "the band below is chi^2(80)'s");
  EXPECT_GT(nees, 57.153);
  EXPECT_LT(nees, 106.629);
}

TEST(SlowParameters, ForgettingFollowsAStiffnessThatMoved) {
  // A log of the estimator's own model whose tyres stiffen from k = 0.9 to 1.1 at 8 s; the
  // solve at 16 s spans 4 ... 16 s (window 12 s). Weighting every sample alike gives a k
  // between the two (about a third of the span is the old tyre); age weights of time constant
  // 2 s (the old tyre's samples weigh e^-4 and less, and so does the earlier posterior) give
  // the new tyre's, with a larger std (fewer effective samples).
  const std::string base =
      "{window_s: 12, period_s: 4, min_window_s: 4, sigma_ax: 0.1, sigma_omega1: 0.05, "
      "sigma_omega2: 0.05, q_vx: 1.0e-3, q_omega: 1.0e-2, slip_stiffness: {sigma0: 0.1}";
  const mhe::SlowParameterOptions o = slowOptions(base + "}");
  std::mt19937 rng(7);
  const std::vector<Sample> log = ownModelLog(0.9, 0.9, 0.9, 16.01, o, &rng, 8.0, 1.1);
  mhe::SlowParameterEstimator alike(fittedModel(), o);
  mhe::SlowParameterEstimator recent(fittedModel(), slowOptions(base + ", forgetting_s: 2}"));
  const auto a = runSlow(&alike, log);
  const auto r = runSlow(&recent, log);
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(r.empty());
  ASSERT_NEAR(a.back().t, 16.0, 0.1);
  ASSERT_NEAR(r.back().t, 16.0, 0.1);
  for (int i = 0; i < 2; ++i) {
    const double k_alike = a.back().parameters.value[i], k_recent = r.back().parameters.value[i];
    std::printf("k%d: alike %.4f (std %.4f), recent %.4f (std %.4f)\n", i + 1, k_alike,
                a.back().sigma[i], k_recent, r.back().sigma[i]);
    EXPECT_LT(k_alike, 1.07) << "k" << i + 1;
    EXPECT_NEAR(k_recent, 1.1, 0.02) << "k" << i + 1;
    EXPECT_GT(r.back().sigma[i], a.back().sigma[i]) << "k" << i + 1;
  }
}

TEST(SlowParameters, DriftBetweenChainedSolvesIsTheTyresRate) {
  // A log of the estimator's own model whose tyres stiffen at 0.006 /s from k = 0.9 (a tyre
  // warming up). A constant k over a 6 s window stands for the tyre at about the window's
  // middle (earlier by the chain prior's weight) and lags the tyre at its end by 3-5 s x
  // 0.006 /s; the drift between chained solves (disjoint data) is the tyre's rate, and the
  // estimate carried by it to the window's end is much closer to the tyre's k there (the
  // window's middle is the centre of its information only where that is uniform: the 4 s
  // sawtooth's drive and brake phases move it). On a constant tyre the drift is no drift
  // (within 3 sigma).
  const mhe::SlowParameterOptions o = slowOptions(
      "{window_s: 6, period_s: 2, min_window_s: 2, sigma_ax: 0.1, sigma_omega1: 0.05, "
      "sigma_omega2: 0.05, q_vx: 1.0e-3, q_omega: 1.0e-2, slip_stiffness: {sigma0: 0.1}}");
  const double rate = 0.006;
  std::mt19937 rng(11);
  const std::vector<Sample> log = ownModelLog(0.9, 0.9, 0.9, 24.01, o, &rng,
                                              std::numeric_limits<double>::infinity(), 1.0, rate);
  mhe::SlowParameterEstimator slow(fittedModel(), o);
  const auto solves = runSlow(&slow, log);
  ASSERT_GE(solves.size(), 10u);
  const mhe::SlowParameterEstimate& last = solves.back();
  ASSERT_NEAR(last.t, 24.0, 0.1);
  for (int i = 0; i < 2; ++i) {
    const double k_end = 0.9 + rate * last.t;
    const double carried = last.parameters.value[i] + last.rate[i] * (last.t - last.center_t[i]);
    std::printf("k%d: window %.4f, t_c %.2f, rate %.5f (std %.5f), carried %.4f, tyre %.4f\n",
                i + 1, last.parameters.value[i], last.center_t[i], last.rate[i], last.rate_sigma[i],
                carried, k_end);
    ASSERT_TRUE(last.rate_given[i]);
    // The window's middle, moved back by the chain prior's weight.
    EXPECT_GT(last.center_t[i], last.t - 6.0) << "k" << i + 1;
    EXPECT_LT(last.center_t[i], last.t - 3.0) << "k" << i + 1;
    EXPECT_NEAR(last.rate[i], rate, 0.25 * rate) << "k" << i + 1;
    EXPECT_LT(last.rate_sigma[i], 0.3 * rate) << "k" << i + 1;
    const double lag = k_end - last.parameters.value[i];
    EXPECT_GT(lag, 0.015) << "k" << i + 1;  // the window lags the tyre
    EXPECT_LT(std::abs(carried - k_end), 0.4 * lag) << "k" << i + 1;
  }
  EXPECT_FALSE(solves.front().rate_given[0]);  // the first solve's prior is no solve
  std::mt19937 rng2(12);
  const std::vector<Sample> still = ownModelLog(0.9, 0.9, 0.9, 24.01, o, &rng2);
  mhe::SlowParameterEstimator constant(fittedModel(), o);
  const auto c = runSlow(&constant, still);
  ASSERT_FALSE(c.empty());
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(c.back().rate_given[i]);
    EXPECT_LT(std::abs(c.back().rate[i]), 3.0 * c.back().rate_sigma[i]) << "k" << i + 1;
  }
}

TEST(SlowParameters, TheInWindowTrendIsTheTyresRate) {
  // The warming tyre of the test above (0.006 /s from 0.9) with stiffness_trend over a 10 s
  // window: the rate r_i inside it is the tyre's (significant), and k_i at the window's end
  // is the tyre's there (no lag);
  // on a constant tyre the rate is no rate (within 3 sigma), so the adoption rule hands on
  // the value at the span's middle.
  const std::string base =
      "{window_s: 10, period_s: 2, min_window_s: 2, sigma_ax: 0.1, sigma_omega1: 0.05, "
      "sigma_omega2: 0.05, q_vx: 1.0e-3, q_omega: 1.0e-2, slip_stiffness: {sigma0: 0.1}";
  const mhe::SlowParameterOptions o = slowOptions(base + ", stiffness_trend: true}");
  const double rate = 0.006;
  std::mt19937 rng(11);
  const std::vector<Sample> log = ownModelLog(0.9, 0.9, 0.9, 30.01, o, &rng,
                                              std::numeric_limits<double>::infinity(), 1.0, rate);
  mhe::SlowParameterEstimator slow(fittedModel(), o);
  const auto solves = runSlow(&slow, log);
  ASSERT_GE(solves.size(), 10u);
  const mhe::SlowParameterEstimate& last = solves.back();
  ASSERT_NEAR(last.t, 30.0, 0.1);
  mhe::AdoptionOptions rule;
  rule.trend_significance = 3.0;
  for (int i = 0; i < 2; ++i) {
    const double k_end = 0.9 + rate * last.t;
    std::printf("k%d: end %.4f (std %.4f), rate %.5f (std %.5f), tyre %.4f\n", i + 1,
                last.parameters.value[i], last.sigma[i], last.trend[i], last.trend_sigma[i], k_end);
    ASSERT_TRUE(last.trend_given[i]);
    EXPECT_NEAR(last.trend[i], rate, 0.25 * rate) << "k" << i + 1;
    EXPECT_GT(std::abs(last.trend[i]), 3.0 * last.trend_sigma[i]) << "k" << i + 1;
    EXPECT_NEAR(last.parameters.value[i], k_end, 0.01) << "k" << i + 1;
    EXPECT_EQ(rule.learnt(last, i).first, last.parameters.value[i]) << "k" << i + 1;
  }
  std::mt19937 rng2(12);
  const std::vector<Sample> still = ownModelLog(0.9, 0.9, 0.9, 30.01, o, &rng2);
  mhe::SlowParameterEstimator constant(fittedModel(), o);
  const auto c = runSlow(&constant, still);
  ASSERT_FALSE(c.empty());
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(c.back().trend_given[i]);
    EXPECT_LT(std::abs(c.back().trend[i]), 3.0 * c.back().trend_sigma[i]) << "k" << i + 1;
    const auto [k_m, sigma_m] = rule.learnt(c.back(), i);
    EXPECT_NEAR(k_m, 0.9, 3.0 * sigma_m) << "k" << i + 1;
    EXPECT_LT(sigma_m, c.back().sigma[i]) << "k" << i + 1;  // the middle is the best-known time
  }
  // Without the trend nothing is given.
  mhe::SlowParameterEstimator plain(fittedModel(), slowOptions(base + "}"));
  const auto p = runSlow(&plain, still);
  ASSERT_FALSE(p.empty());
  EXPECT_FALSE(p.back().trend_given[0]);
}

TEST(SlowParameters, OptionsAreStrict) {
  const auto fails = [](const std::string& yaml, const std::string& key) {
    try {
      slowOptions(yaml);
      ADD_FAILURE() << yaml << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  fails("{window_s: 0.1}", "window_s");
  fails("{window_s: 5, min_window_s: 6}", "min_window_s");
  fails("{window_s: 5, period_s: 6}", "period_s");
  fails("{stride: 0}", "stride");
  fails("{mu_huber_delta: -1}", "mu_huber_delta");
  fails("{mu_change_threshold: -0.1}", "mu_change_threshold");
  fails("{mu_change_sigma_scale: 0.5}", "mu_change_sigma_scale");
  fails("{mu_change_lookback_s: 0}", "mu_change_lookback_s");
  fails("{grade: {mode: estimate}}", "grade.mode");
  fails("{slip_stiffness: {per_tyre: false}}", "slip_stiffness.per_tyre");
  fails("{slip_stiffness: {linear_utilisation: 0.3}}", "slip_stiffness.linear_utilisation");
  fails("{slip_stiffness: {mode: fixed}}", "slip_stiffness.mode");
  fails("{ipopt: {budget_ms: 3}}", "budget_ms");
  fails("{window_s: 60, rate: 100}", "window_s");
  fails("{bogus: 1}", "bogus");
}

/// The window NLP of a tiny linear random walk with a Huber loss on its increments.
struct RandomWalkModel {
  static constexpr int kStates = 2, kParams = 1;
  using Interval = double;  // the measurement of the interval's first node
  int residualCount(const Interval&) const { return 1; }
  template <class T>
  void evaluate(const Eigen::Matrix<T, 2, 1>& x, const Eigen::Matrix<T, 1, 1>& p, const Interval& y,
                Eigen::Matrix<T, 2, 1>* next, T* res) const {
    (*next)(0) = x(0) + T(0.1) * x(1) * p(0);
    (*next)(1) = x(1);
    res[0] = (T(y) - x(0)) / T(0.2);
  }
  Eigen::Vector2d processSigma(const Interval&) const { return {0.05, 0.1}; }
  Eigen::Matrix<double, 1, 1> parameterSigma(const Interval&) const {
    return Eigen::Matrix<double, 1, 1>::Constant(0.01);
  }
  Eigen::Vector2d stateLower() const { return Eigen::Vector2d::Constant(-mhe::kNoBound); }
  Eigen::Vector2d stateUpper() const { return Eigen::Vector2d::Constant(mhe::kNoBound); }
  Eigen::Matrix<double, 1, 1> paramLower() const { return Eigen::Matrix<double, 1, 1>::Zero(); }
  Eigen::Matrix<double, 1, 1> paramUpper() const {
    return Eigen::Matrix<double, 1, 1>::Constant(10.0);
  }
};

TEST(SlowParameters, RobustProcessLossDerivativesMatchFiniteDifferencesAndItsDefaultIsQuadratic) {
  const RandomWalkModel m;
  const std::vector<double> ys = {0.0, 0.1, 0.3, 1.5, 1.6, 1.4};
  std::vector<const double*> ptrs;
  for (const double& y : ys) ptrs.push_back(&y);
  using Nlp = mhe::WindowNlp<RandomWalkModel>;
  const Nlp::VecA mean(0.0, 0.5, 1.0);
  const Nlp::MatA weight = Nlp::MatA::Identity();
  Eigen::VectorXd z(7 * 2 + 1);
  // A step in x(1) between nodes 3 and 4 (an increment far beyond delta).
  // (No increment of x(1) at the kink |r| = delta, where the Hessian jumps.)
  z << 0.0, 0.5, 0.05, 0.57, 0.2, 0.5, 0.35, 3.0, 1.4, 3.13, 1.6, 2.92, 1.5, 3.04, 1.1;
  for (const mhe::HessianMode mode : {mhe::HessianMode::kGaussNewton, mhe::HessianMode::kExact}) {
    Nlp plain(m, ptrs, mean, weight, mhe::RobustLoss{}, mode);
    Nlp robust(m, ptrs, mean, weight, mhe::RobustLoss{}, mode);
    Nlp zero(m, ptrs, mean, weight, mhe::RobustLoss{}, mode);
    robust.setProcessLoss(Eigen::Vector2d(0.0, 1.0));
    zero.setProcessLoss(Eigen::Vector2d::Zero());
    const int n = robust.numVariables();
    double f_plain = 0.0, f_robust = 0.0, f_zero = 0.0;
    ASSERT_TRUE(plain.objective(z.data(), true, &f_plain));
    ASSERT_TRUE(robust.objective(z.data(), true, &f_robust));
    ASSERT_TRUE(zero.objective(z.data(), true, &f_zero));
    EXPECT_EQ(f_zero, f_plain);  // delta 0: bit-identical to the quadratic
    EXPECT_LT(f_robust, f_plain);
    // The gradient against central differences of the cost.
    Eigen::VectorXd g(n);
    ASSERT_TRUE(robust.gradient(z.data(), true, g.data()));
    const auto cost = [&](const Eigen::VectorXd& v) {
      Eigen::VectorXd out(1);
      robust.objective(v.data(), true, &out(0));
      return out;
    };
    test::expectJacobianMatchesDifferences(Eigen::MatrixXd(g.transpose()), cost, z,
                                           "robust process loss gradient", 1e-6);
    if (mode == mhe::HessianMode::kExact) {
      // Away from the kink the exact Hessian is the derivative of the gradient.
      const auto grad = [&](const Eigen::VectorXd& v) {
        Eigen::VectorXd out(n);
        robust.gradient(v.data(), true, out.data());
        return out;
      };
      test::expectJacobianMatchesDifferences(robust.denseHessian(z), grad, z,
                                             "robust process loss Hessian", 1e-5);
    }
  }
}

TEST(SlowParameters, JointEkfAndMheTakeSlowParametersAsKnown) {
  // A plant with 20 % softer tyres: the joint EKF and the MHE with k = 0.8 given follow the
  // truth where the presumed k = 1 leaves them off; the paper EKF and an estimator that
  // estimates k itself refuse.
  const SimulationResult sim = simulatePlant(10.0, 0.8, 0.8, 0.0, {{0.0, 1.0}}, 3);
  SlowParameters soft;
  soft.set(SlowParameters::kStiffnessFront, 0.8);
  soft.set(SlowParameters::kStiffnessRear, 0.8);
  const double mu_true = sim.log.truth.back().mu_max;
  for (const char* name : {"ekf-fitted", "mhe-fitted"}) {
    const std::string file =
        std::string(MOTOMU_DATA_DIR) + "/benchmarks/estimators/" + name + ".yaml";
    YAML::Node root = loadYamlFile(file);
    if (std::string(name) == "mhe-fitted") root["options"]["budget_ms"] = 0;
    auto presumed = registry().build(ConfigMap(root, file));
    auto given = registry().build(ConfigMap(root, file));
    ASSERT_TRUE(given->setSlowParameters(soft)) << name;
    Estimate ep, eg;
    for (const Sample& s : sim.log.samples) {
      ep = presumed->update(s);
      eg = given->update(s);
    }
    EXPECT_NEAR(eg.mu_max, mu_true, 0.08 * mu_true) << name;
    EXPECT_GT(std::abs(ep.mu_max - mu_true), std::abs(eg.mu_max - mu_true)) << name;
  }
  const std::string dir = std::string(MOTOMU_DATA_DIR) + "/benchmarks/estimators/";
  EXPECT_FALSE(registry().buildFromFile(dir + "ekf-paper.yaml")->setSlowParameters(soft));
  YAML::Node k = loadYamlFile(dir + "ekf.yaml");
  k["options"]["slip_stiffness"]["mode"] = "estimate";
  EXPECT_FALSE(registry().build(ConfigMap(k, dir + "ekf.yaml"))->setSlowParameters(soft));
  // ekf-fitted estimates the offset itself: it takes k but not b.
  SlowParameters offset;
  offset.set(SlowParameters::kAxOffset, 0.1);
  EXPECT_FALSE(registry().buildFromFile(dir + "ekf-fitted.yaml")->setSlowParameters(offset));
  SlowParameters nan;
  nan.set(SlowParameters::kRadiusScale, std::nan(""));
  EXPECT_THROW(registry().buildFromFile(dir + "ekf.yaml")->setSlowParameters(nan),
               std::invalid_argument);
}

/// A two-timescale config (YAML text) as a ConfigMap of file `name`.
ConfigMap config(const std::string& yaml, const std::string& name = "tts.yaml") {
  return ConfigMap(YAML::Load(yaml), name);
}

constexpr const char* kTwoTimescale =
    "type: two-timescale\n"
    "fast: {use: ekf-fitted}\n"
    "slow: {window_s: 8, period_s: 2}\n"
    "adopt: {stiffness: 0.02}\n";

TEST(TwoTimescale, TheFastPartSeesOnlyPastSamples) {
  // The same log with everything after 9 s replaced by garbage: every estimate up to 9 s is
  // bit-identical, including the adopted stiffness (solves at 2, 4, 6, 8 s).
  const SimulationResult sim = simulatePlant(12.0, 0.85, 0.85, 0.0, {{0.0, 1.0}}, 9);
  std::vector<Sample> poisoned = sim.log.samples;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> junk(-1e4, 1e4);
  std::size_t cut = 0;
  for (std::size_t j = 0; j < poisoned.size(); ++j) {
    if (poisoned[j].t <= 9.0) {
      cut = j + 1;
      continue;
    }
    Sample& s = poisoned[j];
    s.T1 = junk(rng), s.T2 = junk(rng), s.ax = junk(rng), s.omega1 = junk(rng);
    s.omega2 = std::nan("");
  }
  auto a = registry().build(config(kTwoTimescale));
  auto b = registry().build(config(kTwoTimescale));
  for (std::size_t j = 0; j < poisoned.size(); ++j) {
    const Estimate ea = a->update(sim.log.samples[j]);
    const Estimate eb = b->update(poisoned[j]);
    if (j >= cut) continue;
    ASSERT_EQ(ea.mu_max, eb.mu_max) << "t = " << sim.log.samples[j].t;
    ASSERT_EQ(ea.mu_sigma, eb.mu_sigma);
    ASSERT_EQ(ea.vx, eb.vx);
    ASSERT_EQ(ea.stiffness[0], eb.stiffness[0]);
    ASSERT_EQ(ea.stiffness[1], eb.stiffness[1]);
  }
  const auto& tts = dynamic_cast<const mhe::TwoTimescaleEstimator&>(*a);
  EXPECT_GE(tts.slow().statistics().solves, 4);
  EXPECT_GE(tts.adoptions(), 1);  // the fast filter did take a slow estimate before the cut
}

TEST(TwoTimescale, ReportsTheSlowStiffnessAndAdoptsOnlyWhatIsLearnt) {
  const SimulationResult sim = simulatePlant(12.0, 0.85, 1.1, 0.0, {{0.0, 1.0}}, 4);
  auto est = registry().build(config(kTwoTimescale));
  Estimate first = est->update(sim.log.samples.front());
  EXPECT_EQ(first.stiffness_count, 2);
  EXPECT_EQ(first.stiffness[0], 1.0);  // the prior before the first solve
  EXPECT_FALSE(first.stiffness_learned);
  Estimate e;
  for (const Sample& s : sim.log.samples) e = est->update(s);
  EXPECT_NEAR(e.stiffness[0], 0.85, 0.03);
  EXPECT_NEAR(e.stiffness[1], 1.1, 0.035);
  EXPECT_TRUE(e.stiffness_learned);
  EXPECT_TRUE(e.ax_offset_estimated);  // ekf-fitted's own offset state
  const auto& tts = dynamic_cast<const mhe::TwoTimescaleEstimator&>(*est);
  EXPECT_TRUE(tts.adopted().given[0]);
  EXPECT_EQ(tts.adopted().value[0], tts.slow().latest().parameters.value[0]);
  // At low excitation with a strict threshold nothing is adopted: the fast filter keeps k = 1.
  const SimulationResult low = simulatePlant(6.0, 0.85, 0.85, 0.0, {{0.0, 1.0}}, 4, 0.15);
  auto strict = registry().build(
      config("type: two-timescale\nfast: ekf-fitted\nslow: {window_s: 4, period_s: 2}\n"
             "adopt: {stiffness: 1.0e-4}\n"));
  for (const Sample& s : low.log.samples) strict->update(s);
  const auto& st = dynamic_cast<const mhe::TwoTimescaleEstimator&>(*strict);
  EXPECT_GE(st.slow().statistics().solves, 2);
  EXPECT_EQ(st.adoptions(), 0);
  EXPECT_EQ(st.adopted().value[0], 1.0);
}

TEST(TwoTimescale, SignificanceKeepsThePresumedStiffnessWhereTheDataCannotTellItApart) {
  mhe::AdoptionOptions rule;
  rule.significance = 2.0;
  EXPECT_FALSE(rule.significant(SlowParameters::kStiffnessFront, 0.99, 0.006));
  EXPECT_TRUE(rule.significant(SlowParameters::kStiffnessFront, 0.98, 0.006));
  EXPECT_TRUE(rule.significant(SlowParameters::kAxOffset, -0.2, 0.05));  // nominal 0
  EXPECT_FALSE(rule.significant(SlowParameters::kAxOffset, 0.05, 0.05));
  rule.significance = 0.0;
  EXPECT_TRUE(rule.significant(SlowParameters::kStiffnessRear, 1.0001, 0.01));
  // On the files' tyres the learnt k stays within 3 std of 1: the fast filter keeps exactly
  // 1 (it was handed on, as nominal); on a 15 % softer front tyre it takes the learnt value.
  const std::string yaml =
      "type: two-timescale\nfast: {use: ekf-fitted}\nslow: {window_s: 8, period_s: 2}\n"
      "adopt: {stiffness: 0.02, significance: 3}\n";
  for (const double lkx : {1.0, 0.85}) {
    const SimulationResult sim = simulatePlant(12.0, lkx, 1.0, 0.0, {{0.0, 1.0}}, 4);
    auto est = registry().build(config(yaml));
    for (const Sample& s : sim.log.samples) est->update(s);
    const auto& tts = dynamic_cast<const mhe::TwoTimescaleEstimator&>(*est);
    const mhe::SlowParameterEstimate& slow = tts.slow().latest();
    ASSERT_TRUE(slow.available);
    ASSERT_LE(slow.sigma[0], 0.02);
    EXPECT_GE(tts.adoptions(), 1);
    EXPECT_TRUE(tts.adopted().given[0]);
    if (lkx == 1.0) {
      EXPECT_NE(slow.parameters.value[0], 1.0);
      EXPECT_LE(std::abs(slow.parameters.value[0] - 1.0), 3.0 * slow.sigma[0]);
      EXPECT_EQ(tts.adopted().value[0], 1.0);
    } else {
      EXPECT_EQ(tts.adopted().value[0], slow.parameters.value[0]);
      EXPECT_NEAR(tts.adopted().value[0], 0.85, 0.03);
    }
  }
}

TEST(TwoTimescale, ASignificantDriftCarriesTheStiffnessForward) {
  // A solve at 40 s whose k_1 = 0.90 stands for 30 s and drifts at +0.004 /s (z = 8): with the
  // drift test the fast estimator gets k_1 carried to the middle of the next period,
  // 0.90 + 0.004 (40 + 2.5 - 30) = 0.95; k_2's drift (z = 1) is no drift, so it gets the
  // significance rule's value. Without the test (0) both get the window's k.
  mhe::SlowParameterOptions slow = slowOptions("{window_s: 20, period_s: 5}");
  mhe::SlowParameterEstimate est;
  est.available = true;
  est.t = 40.0;
  for (int i = 0; i < 2; ++i) {
    est.parameters.set(i, 0.90);
    est.sigma[i] = 0.008;
    est.center_t[i] = 30.0;
    est.rate_given[i] = true;
    est.rate_sigma[i] = 0.0005;
  }
  est.rate[0] = 0.004;
  est.rate[1] = 0.0005;
  mhe::AdoptionOptions rule;
  rule.significance = 2.0;
  EXPECT_EQ(rule.handedOn(est, 0, slow), 0.90);
  EXPECT_EQ(rule.handedOn(est, 1, slow), 0.90);
  rule.drift_significance = 3.0;
  EXPECT_NEAR(rule.handedOn(est, 0, slow), 0.95, 1e-12);
  EXPECT_EQ(rule.handedOn(est, 1, slow), 0.90);
  // The carried value stays within k's bounds and the lead within a window.
  est.rate[0] = 0.1;
  EXPECT_EQ(rule.handedOn(est, 0, slow), slow.slip_stiffness.max);
  est.rate[0] = 0.004;
  est.center_t[0] = -100.0;
  EXPECT_NEAR(rule.handedOn(est, 0, slow), 0.90 + 0.004 * slow.window_s, 1e-12);
  // Only a stiffening tyre's drift is carried with drift_direction stiffening.
  rule.drift_direction = mhe::DriftDirection::kStiffening;
  EXPECT_NEAR(rule.handedOn(est, 0, slow), 0.90 + 0.004 * slow.window_s, 1e-12);
  est.rate[0] = -0.004;
  EXPECT_EQ(rule.handedOn(est, 0, slow), 0.90);
  rule.drift_direction = mhe::DriftDirection::kBoth;
  EXPECT_NEAR(rule.handedOn(est, 0, slow), 0.90 - 0.004 * slow.window_s, 1e-12);
  // No drift known (the first solve of a segment): the significance rule.
  est.rate_given[0] = false;
  EXPECT_EQ(rule.handedOn(est, 0, slow), 0.90);
  est.parameters.value[0] = 1.004;  // within 2 std of 1
  EXPECT_EQ(rule.handedOn(est, 0, slow), 1.0);
}

TEST(TwoTimescale, AnInsignificantTrendHandsOnTheValueAtTheSpansMiddle) {
  // A 20 s span ending at 40 s with k_1 = 0.95 at its end: a rate of +0.005 /s with std 0.001
  // (z = 5) is a drifting tyre, handed on at the end; +0.001 /s (z = 1) is no drift, handed on
  // as the middle's k_m = 0.95 - 0.001 * 10 = 0.94 with
  //   sigma_m^2 = 0.01^2 + 10^2 0.001^2 - 20 * 8e-6 = 4e-5.
  mhe::SlowParameterOptions slow = slowOptions("{window_s: 20, period_s: 5}");
  mhe::SlowParameterEstimate est;
  est.available = true;
  est.t = 40.0;
  est.span_s = 20.0;
  for (int i = 0; i < 2; ++i) {
    est.parameters.set(i, 0.95);
    est.sigma[i] = 0.01;
    est.trend_given[i] = true;
    est.trend_sigma[i] = 0.001;
    est.trend_covariance[i] = 8e-6;
  }
  est.trend[0] = 0.005;
  est.trend[1] = 0.001;
  mhe::AdoptionOptions rule;
  EXPECT_EQ(rule.learnt(est, 1).first, 0.95);  // trend_significance 0: always the end
  EXPECT_EQ(rule.learnt(est, 1).second, 0.01);
  rule.trend_significance = 3.0;
  EXPECT_EQ(rule.learnt(est, 0).first, 0.95);
  EXPECT_EQ(rule.learnt(est, 0).second, 0.01);
  EXPECT_NEAR(rule.learnt(est, 1).first, 0.94, 1e-12);
  EXPECT_NEAR(rule.learnt(est, 1).second, std::sqrt(4e-5), 1e-12);
  EXPECT_NEAR(rule.handedOn(est, 1, slow), 0.94, 1e-12);
  // The significance test against the presumed 1 uses sigma_m: 0.994 at the middle (z = 0.9)
  // is handed on as 1.
  est.parameters.value[1] = 1.004;
  rule.significance = 3.0;
  EXPECT_EQ(rule.handedOn(est, 1, slow), 1.0);
  EXPECT_EQ(rule.handedOn(est, 0, slow), 0.95);
  // Without a trend (or for the errors) the rule changes nothing.
  est.trend_given[1] = false;
  EXPECT_EQ(rule.learnt(est, 1).first, 1.004);
  est.parameters.set(SlowParameters::kAxOffset, 0.3);
  est.sigma[SlowParameters::kAxOffset] = 0.02;
  EXPECT_EQ(rule.learnt(est, SlowParameters::kAxOffset).first, 0.3);
}

TEST(TwoTimescale, BadConfigsNameFileLineAndKey) {
  const auto fails = [](const std::string& yaml, const std::string& key, int line) {
    try {
      registry().build(config(yaml));
      ADD_FAILURE() << yaml << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_NE(std::string(e.what()).find("tts.yaml:" + std::to_string(line)), std::string::npos)
          << e.what();
    }
  };
  fails("type: two-timescale\nfast: ekf\nslow:\n  window_s: -1\n", "slow.window_s", 4);
  fails("type: two-timescale\nfast: ekf\nslow:\n  bogus: 1\n", "slow.bogus", 4);
  fails("type: two-timescale\nfast: ekf\nslow:\n  grade: {mode: estimate}\n", "slow.grade.mode", 4);
  fails("type: two-timescale\nfast: ekf\nadopt:\n  stiffness: 0\n", "adopt.stiffness", 4);
  fails("type: two-timescale\nfast: ekf\nadopt:\n  significance: -1\n", "adopt.significance", 4);
  fails("type: two-timescale\nfast: ekf\nadopt:\n  drift_significance: 11\n",
        "adopt.drift_significance", 4);
  fails("type: two-timescale\nfast: ekf\nadopt:\n  drift_direction: up\n", "adopt.drift_direction",
        4);
  fails("type: two-timescale\nfast: ekf\nadopt:\n  trend_significance: -0.5\n",
        "adopt.trend_significance", 4);
  fails("type: two-timescale\nfast: ekf\nslow:\n  forgetting_s: -2\n", "slow.forgetting_s", 4);
  fails("type: two-timescale\n\nfast: ekf-paper\n", "fast", 3);  // cannot take k
  fails("type: two-timescale\nfast:\n  type: ekf\n  options:\n    q_mu: -1\n", "fast.options.q_mu",
        5);
  fails("type: two-timescale\nslow: {}\n", "fast", 1);
  fails("type: two-timescale\nfast: ekf\nwhat: 1\n", "what", 3);
  // The CLI exits with 2 and names the key.
  const std::string path = ::testing::TempDir() + "/bad_tts.yaml";
  std::ofstream(path) << "type: two-timescale\nfast: ekf\nslow:\n  period_s: 0\n";
  const std::string log = ::testing::TempDir() + "/tts_log.csv";
  std::ofstream(log) << "t,T1,T2,ax,omega1,omega2\n0,0,0,0,66,66\n0.001,0,0,0,66,66\n";
  const test_support::CliResult r =
      test_support::runCli("estimate --config " + path + " --log " + log + " --out " +
                           ::testing::TempDir() + "/out.csv");
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.all().find("slow.period_s"), std::string::npos) << r.all();
}

}  // namespace

namespace conformance {
/// The shipped two-timescale config with a short slow window (the contract does not depend on
/// its length; the fixture's logs are 10-24 s).
ConformanceCase twoTimescaleCase() {
  ConformanceCase c;
  c.name = "two_timescale";
  c.config_file = MOTOMU_DATA_DIR "/benchmarks/estimators/two-timescale-ekf.yaml";
  c.options_path = {"slow"};
  c.build = [](const ConfigMap& cfg) {
    YAML::Node root = cfg.yaml();
    if (root["slow"]["window_s"].as<double>() > 6.0) root["slow"]["window_s"] = 6.0;
    if (root["slow"]["period_s"].as<double>() > 2.0) root["slow"]["period_s"] = 2.0;
    return registry().build(ConfigMap(root, cfg.file()));
  };
  c.bad_options = {{"window_s", "-3"},       {"period_s", "0"},       {"stride", "0"},
                   {"mu_huber_delta", "-1"}, {"mu_lower", "2.0"},     {"q_mu", "-1"},
                   {"ipopt", "{tol: -1}"},   {"ipopt", "{bogus: 1}"}, {"forgetting_s", "-1"}};
  return c;
}
INSTANTIATE_TEST_SUITE_P(TwoTimescale, EstimatorConformance, ::testing::Values(twoTimescaleCase()),
                         conformanceCaseName);
}  // namespace conformance

}  // namespace motomu
