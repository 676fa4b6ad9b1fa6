/// @file test_metrics.cpp
/// Metric rules on hand-made traces.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "motomu/harness/metrics.hpp"

namespace motomu::harness {
namespace {

/// A trace sampled at 10 Hz from 0 to t_end (inclusive).
struct Trace {
  std::vector<double> t, mu, hat;
  Trace(double t_end, double mu0) {
    for (int i = 0; i * 0.1 <= t_end + 1e-9; ++i) {
      t.push_back(i * 0.1);
      mu.push_back(mu0);
      hat.push_back(mu0);
    }
  }
  std::size_t at(double time) const { return static_cast<std::size_t>(std::lround(time / 0.1)); }
  void setTrue(double from, double value) {
    for (std::size_t i = at(from); i < t.size(); ++i) mu[i] = value;
  }
  void setHat(double from, double to, double value) {
    for (std::size_t i = at(from); i < t.size() && i < at(to); ++i) hat[i] = value;
  }
};

TEST(Metrics, EnterAndStayDiffersFromFirstEntry) {
  Trace tr(10.0, 1.0);
  tr.setTrue(2.0, 0.5);
  tr.setHat(2.0, 3.0, 0.9);    // outside (band 0.05)
  tr.setHat(3.0, 3.5, 0.52);   // first entry at 3.0
  tr.setHat(3.5, 5.0, 0.7);    // leaves again
  tr.setHat(5.0, 11.0, 0.53);  // enters for good at 5.0
  const RunMetrics m = computeRunMetrics(tr.t, tr.mu, tr.hat, {2.0}, {0.10, 1.0});
  ASSERT_EQ(m.windows.size(), 2u);
  EXPECT_EQ(m.windows[0].index, 0);
  EXPECT_TRUE(m.windows[0].converged);
  EXPECT_NEAR(*m.windows[0].delay_s, 0.0, 1e-12);
  const WindowMetrics& w = m.windows[1];
  EXPECT_EQ(w.index, 1);
  EXPECT_DOUBLE_EQ(w.mu_before, 1.0);
  EXPECT_DOUBLE_EQ(w.mu_after, 0.5);
  ASSERT_TRUE(w.converged);
  EXPECT_NEAR(*w.delay_s, 3.0, 1e-9);
  ASSERT_TRUE(w.first_entry_s.has_value());
  EXPECT_NEAR(*w.first_entry_s, 1.0, 1e-9);
  EXPECT_EQ(m.steps, 1);
  EXPECT_EQ(m.converged_steps, 1);
  EXPECT_DOUBLE_EQ(m.convergedFraction(), 1.0);
}

TEST(Metrics, OverEstimationTimeCountsOnlyEstimatesAboveTheBand) {
  Trace tr(10.0, 1.0);
  tr.setTrue(2.0, 0.5);
  tr.setHat(2.0, 3.0, 0.9);                                       // 0.9 > 0.55: over for 1.0 s
  tr.setHat(3.0, 4.0, 0.55);                                      // at the band edge: not over
  tr.setHat(4.0, 4.5, 0.6);                                       // over for 0.5 s
  tr.setHat(4.5, 5.0, std::numeric_limits<double>::quiet_NaN());  // unknown: not over
  tr.setHat(5.0, 11.0, 0.3);  // under-estimate: conservative, not over
  const RunMetrics m = computeRunMetrics(tr.t, tr.mu, tr.hat, {2.0}, {0.10, 1.0});
  ASSERT_EQ(m.windows.size(), 2u);
  EXPECT_NEAR(m.windows[1].overestimate_s, 1.5, 1e-9);
  EXPECT_TRUE(m.windows[1].downward());
  EXPECT_DOUBLE_EQ(m.windows[0].overestimate_s, 0.0);
  EXPECT_FALSE(m.windows[0].downward());  // the initial window is not a step
}

TEST(Metrics, OverEstimationHoldsTheLastSampleForThePreviousSpacing) {
  Trace tr(3.0, 1.0);
  tr.setTrue(1.0, 0.5);
  tr.setHat(1.0, 4.0, 1.0);  // never follows: over from 1.0 s to the end
  const RunMetrics m = computeRunMetrics(tr.t, tr.mu, tr.hat, {1.0}, {0.10, 1.0});
  ASSERT_EQ(m.windows.size(), 2u);
  // Samples 1.0 ... 3.0 (21 samples), each held for 0.1 s.
  EXPECT_NEAR(m.windows[1].overestimate_s, 2.1, 1e-9);
  EXPECT_FALSE(m.windows[1].converged);
}

TEST(Metrics, BandEdgeIsInsideAndRelativeToTrueValue) {
  Trace tr(4.0, 1.0);
  tr.setTrue(1.0, 0.4);
  tr.setHat(1.0, 2.0, 0.5);   // 25 % off
  tr.setHat(2.0, 5.0, 0.44);  // 10 % of 0.4 = 0.04: exactly at the edge (within fp)
  const RunMetrics m = computeRunMetrics(tr.t, tr.mu, tr.hat, {1.0}, {0.101, 1.0});
  ASSERT_TRUE(m.windows[1].converged);
  EXPECT_NEAR(*m.windows[1].delay_s, 1.0, 1e-9);
  const RunMetrics tight = computeRunMetrics(tr.t, tr.mu, tr.hat, {1.0}, {0.09, 1.0});
  EXPECT_FALSE(tight.windows[1].converged);
}

TEST(Metrics, NeverConverged) {
  Trace tr(6.0, 1.0);
  tr.setTrue(2.0, 0.6);
  tr.setHat(2.0, 4.0, 0.62);  // enters ...
  tr.setHat(4.0, 7.0, 0.9);   // ... and leaves before the end of the window
  const RunMetrics m = computeRunMetrics(tr.t, tr.mu, tr.hat, {2.0}, {});
  const WindowMetrics& w = m.windows[1];
  EXPECT_FALSE(w.converged);
  EXPECT_FALSE(w.delay_s.has_value());
  ASSERT_TRUE(w.first_entry_s.has_value());
  EXPECT_NEAR(*w.first_entry_s, 0.0, 1e-9);
  EXPECT_EQ(m.converged_steps, 0);
  EXPECT_DOUBLE_EQ(m.convergedFraction(), 0.0);

  Trace never(6.0, 1.0);
  never.setTrue(2.0, 0.6);
  never.setHat(2.0, 7.0, 1.0);
  const RunMetrics n = computeRunMetrics(never.t, never.mu, never.hat, {2.0}, {});
  EXPECT_FALSE(n.windows[1].first_entry_s.has_value());
  EXPECT_FALSE(n.windows[1].converged);
}

TEST(Metrics, WindowEndsAtNextStep) {
  // Converged in the first step's window only just before the second step: the second step's
  // samples do not belong to the first window.
  Trace tr(10.0, 1.0);
  tr.setTrue(2.0, 0.5);
  tr.setTrue(6.0, 1.0);
  tr.setHat(2.0, 5.5, 0.8);
  tr.setHat(5.5, 6.0, 0.5);   // in band for the last 0.5 s of window 1
  tr.setHat(6.0, 11.0, 0.5);  // never in band in window 2
  const RunMetrics m = computeRunMetrics(tr.t, tr.mu, tr.hat, {2.0, 6.0}, {});
  ASSERT_EQ(m.windows.size(), 3u);
  ASSERT_TRUE(m.windows[1].converged);
  EXPECT_NEAR(*m.windows[1].delay_s, 3.5, 1e-9);
  EXPECT_EQ(m.windows[1].samples, 40);
  EXPECT_FALSE(m.windows[2].converged);
  EXPECT_DOUBLE_EQ(m.windows[2].mu_before, 0.5);
  EXPECT_DOUBLE_EQ(m.windows[2].mu_after, 1.0);
  EXPECT_EQ(m.steps, 2);
  EXPECT_DOUBLE_EQ(m.convergedFraction(), 0.5);
}

TEST(Metrics, StepAtTheEndOfTheRunIsNotScored) {
  // A step at the last sample (a one-sample window) and one a sample before the end: shorter
  // than kMinWindowS, not scored (not "not converged"); a step after the end: not observable.
  for (const double ts : {5.0, 4.9}) {
    Trace tr(5.0, 1.0);
    tr.setTrue(ts, 0.5);  // mu_hat stays 1.0: out of the new band
    const RunMetrics m = computeRunMetrics(tr.t, tr.mu, tr.hat, {ts, 7.0}, {});
    ASSERT_EQ(m.windows.size(), 1u) << ts;
    EXPECT_EQ(m.windows[0].index, 0);
    EXPECT_EQ(m.steps, 0);
    EXPECT_EQ(m.converged_steps, 0);
    EXPECT_DOUBLE_EQ(m.convergedFraction(), 1.0);
  }
  // 0.6 s before the end: scored, and judged on its 7 samples.
  Trace tr(5.0, 1.0);
  tr.setTrue(4.4, 0.5);
  const RunMetrics m = computeRunMetrics(tr.t, tr.mu, tr.hat, {4.4}, {});
  ASSERT_EQ(m.windows.size(), 2u);
  EXPECT_EQ(m.windows[1].index, 1);
  EXPECT_EQ(m.windows[1].samples, 7);
  EXPECT_EQ(m.steps, 1);
  EXPECT_FALSE(m.windows[1].converged);
  tr.setHat(4.8, 6.0, 0.5);
  const RunMetrics m2 = computeRunMetrics(tr.t, tr.mu, tr.hat, {4.4}, {});
  ASSERT_TRUE(m2.windows[1].converged);
  EXPECT_NEAR(*m2.windows[1].delay_s, 0.4, 1e-9);
}

TEST(Metrics, WindowsShorterThanTheMinimumAreDroppedAndKeepTheIndices) {
  // Steps at 0.3 s (initial window 0.3 s), 3.0 s and 3.2 s (window 0.2 s), 3.7 s (0.5 s:
  // exactly the minimum, scored), end 6.0 s.
  ASSERT_DOUBLE_EQ(kMinWindowS, 0.5);
  Trace tr(6.0, 1.0);
  tr.setTrue(0.3, 0.8);
  tr.setTrue(3.0, 0.5);
  tr.setTrue(3.2, 0.9);
  tr.setTrue(3.7, 0.6);
  const std::vector<double> steps = {0.3, 3.0, 3.2, 3.7};
  EXPECT_EQ(scoredWindows(steps, 0.0, 6.0), (std::vector<bool>{false, true, false, true, true}));
  const RunMetrics m = computeRunMetrics(tr.t, tr.mu, tr.hat, steps, {});
  ASSERT_EQ(m.windows.size(), 3u);
  EXPECT_EQ(m.windows[0].index, 1);
  EXPECT_EQ(m.windows[0].samples, 27);  // 0.3 ... 2.9: the dropped window is not merged in
  EXPECT_EQ(m.windows[1].index, 3);
  EXPECT_EQ(m.windows[1].samples, 5);
  EXPECT_DOUBLE_EQ(m.windows[1].mu_before, 0.5);
  EXPECT_DOUBLE_EQ(m.windows[1].mu_after, 0.9);
  EXPECT_EQ(m.windows[2].index, 4);
  EXPECT_DOUBLE_EQ(m.windows[2].mu_before, 0.9);
  EXPECT_EQ(m.steps, 3);
  // Unobservable steps are not windows at all (element k: the k-th observable step).
  EXPECT_EQ(scoredWindows({0.0, 2.0, 9.0}, 0.0, 6.0), (std::vector<bool>{true, true}));
  EXPECT_EQ(scoredWindows({}, 0.0, 0.4), (std::vector<bool>{false}));
}

TEST(Metrics, StepAtTheFirstSampleIsTheInitialCondition) {
  Trace tr(3.0, 0.7);
  const RunMetrics m = computeRunMetrics(tr.t, tr.mu, tr.hat, {0.0}, {});
  ASSERT_EQ(m.windows.size(), 1u);
  EXPECT_EQ(m.windows[0].index, 0);
  EXPECT_EQ(m.steps, 0);
  EXPECT_DOUBLE_EQ(m.convergedFraction(), 1.0);
}

TEST(Metrics, SampleJustBeforeTheStepTimeWithinRoundingBelongsToTheStep) {
  // Samples every 0.1 s (times scaled by 10 to keep windows above kMinWindowS).
  std::vector<double> t = {0.0, 1.0, 2.0, 3.0000000000000004 - 1e-14, 4.0, 5.0};
  std::vector<double> mu = {1.0, 1.0, 1.0, 0.5, 0.5, 0.5};
  std::vector<double> hat = {1.0, 1.0, 1.0, 0.5, 0.5, 0.5};
  const RunMetrics m = computeRunMetrics(t, mu, hat, {3.0000000000000004}, {0.1, 0.0});
  ASSERT_EQ(m.windows.size(), 2u);
  EXPECT_DOUBLE_EQ(m.windows[1].mu_before, 1.0);
  EXPECT_DOUBLE_EQ(m.windows[1].mu_after, 0.5);
  EXPECT_EQ(m.windows[1].samples, 3);
  ASSERT_TRUE(m.windows[1].converged);
  EXPECT_GE(*m.windows[1].delay_s, 0.0);
  EXPECT_LT(*m.windows[1].delay_s, 1e-12);
}

TEST(Metrics, NanEstimateIsOutsideTheBandAndVoidsRmse) {
  Trace tr(4.0, 1.0);
  tr.setTrue(1.0, 0.5);
  tr.setHat(1.0, 5.0, 0.5);
  tr.hat.back() = std::numeric_limits<double>::quiet_NaN();
  const RunMetrics m = computeRunMetrics(tr.t, tr.mu, tr.hat, {1.0}, {});
  EXPECT_FALSE(m.windows[1].converged);
  EXPECT_FALSE(m.rmse.has_value());
}

TEST(Metrics, RmseSkipsTheFirstSecond) {
  Trace tr(3.0, 1.0);
  tr.setHat(0.0, 1.0, 5.0);  // huge error in the first second only
  tr.setHat(1.0, 4.0, 1.1);  // constant error 0.1 afterwards
  const RunMetrics m = computeRunMetrics(tr.t, tr.mu, tr.hat, {}, {0.1, 1.0});
  ASSERT_TRUE(m.rmse.has_value());
  EXPECT_NEAR(*m.rmse, 0.1, 1e-12);
  EXPECT_NEAR(*m.max_abs_error, 0.1, 1e-12);
  const RunMetrics all = computeRunMetrics(tr.t, tr.mu, tr.hat, {}, {0.1, 0.0});
  EXPECT_GT(*all.rmse, 1.0);
}

TEST(Threshold, LowestValueAtAndAboveWhichAllMeetTheRequirement) {
  // Non-monotone: 0.5 passes, 0.6 fails, 0.7+ pass -> threshold 0.7, not 0.5.
  const std::vector<SweepCount> pts = {
      {0.4, 10, 20}, {0.5, 20, 20}, {0.6, 18, 20}, {0.7, 19, 20}, {0.8, 20, 20}};
  EXPECT_DOUBLE_EQ(*excitationThreshold(pts), 0.7);  // 19/20 = 0.95 counts exactly
  // Order of the points does not matter.
  std::vector<SweepCount> shuffled = {pts[4], pts[1], pts[3], pts[0], pts[2]};
  EXPECT_DOUBLE_EQ(*excitationThreshold(shuffled), 0.7);
}

TEST(Threshold, NoneWhenTheTopFails) {
  EXPECT_FALSE(excitationThreshold({{0.4, 20, 20}, {0.8, 18, 20}}).has_value());
  EXPECT_FALSE(excitationThreshold({}).has_value());
  // A grid value without any step gives no evidence: fails.
  EXPECT_FALSE(excitationThreshold({{0.4, 20, 20}, {0.8, 0, 0}}).has_value());
  EXPECT_DOUBLE_EQ(*excitationThreshold({{0.3, 1, 1}, {0.4, 1, 1}}), 0.3);
  EXPECT_THROW(excitationThreshold({{0.4, 1, 1}, {0.4, 1, 1}}), std::invalid_argument);
}

TEST(Threshold, CustomRequirement) {
  EXPECT_DOUBLE_EQ(*excitationThreshold({{0.4, 5, 10}, {0.6, 8, 10}}, 0.5), 0.4);
  EXPECT_DOUBLE_EQ(*excitationThreshold({{0.4, 5, 10}, {0.6, 8, 10}}, 0.8), 0.6);
  EXPECT_FALSE(excitationThreshold({{0.4, 5, 10}, {0.6, 8, 10}}, 0.81).has_value());
}

TEST(Histogram, QuantilesWithinHalfAPercent) {
  LogHistogram h;
  for (int i = 1; i <= 1000; ++i) h.add(static_cast<double>(i));
  EXPECT_EQ(h.count(), 1000);
  EXPECT_DOUBLE_EQ(h.max(), 1000.0);
  EXPECT_DOUBLE_EQ(h.min(), 1.0);
  EXPECT_NEAR(h.quantile(0.5), 500.0, 500.0 * 0.006);
  EXPECT_NEAR(h.quantile(0.99), 990.0, 990.0 * 0.006);
  EXPECT_LE(h.quantile(1.0), 1000.0);
  EXPECT_NEAR(h.quantile(1.0), 1000.0, 1000.0 * 0.006);
  EXPECT_GE(h.quantile(0.0), 1.0);  // never below the exact minimum
  EXPECT_NEAR(h.quantile(0.0), 1.0, 0.006);
  LogHistogram a, b;
  for (int i = 1; i <= 500; ++i) a.add(i);
  for (int i = 501; i <= 1000; ++i) b.add(i);
  a.merge(b);
  EXPECT_EQ(a.bins(), h.bins());
  EXPECT_DOUBLE_EQ(a.quantile(0.5), h.quantile(0.5));
  const LogHistogram r = LogHistogram::fromParts(h.bins(), h.min(), h.max(), h.sum());
  EXPECT_EQ(r.count(), h.count());
  EXPECT_DOUBLE_EQ(r.quantile(0.99), h.quantile(0.99));
}

TEST(Histogram, IntegerMedian) {
  IntHistogram h;
  EXPECT_FALSE(h.median().has_value());
  for (int v : {3, 1, 4, 1, 5}) h.add(v);
  EXPECT_EQ(*h.median(), 3);
  EXPECT_EQ(*h.max(), 5);
  h.add(9);  // 6 values: lower median
  EXPECT_EQ(*h.median(), 3);
}

}  // namespace
}  // namespace motomu::harness
