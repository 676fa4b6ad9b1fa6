/// One field list per window (visitFields): the case JSON writes and reads exactly its fields.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "motomu/harness/metrics.hpp"
#include "motomu/harness/results.hpp"

namespace motomu::harness {
namespace {

/// A window whose every field differs from its default.
WindowMetrics fullWindow() {
  WindowMetrics w;
  w.index = 3;
  w.t_start = 12.5;
  w.mu_before = 1.1;
  w.mu_after = 0.4;
  w.converged = true;
  w.delay_s = 0.75;
  w.first_entry_s = 0.25;
  w.samples = 417;
  w.overestimate_s = 0.125;
  w.info_delay_s = 0.0625;
  w.info_delay_unknown_tyre_s = 0.5;
  return w;
}

TEST(WindowFields, TheCaseJsonHoldsExactlyTheVisitedFields) {
  std::set<std::string> names;
  const WindowMetrics w = fullWindow();
  visitFields(w, [&names](const char* name, const auto&) { names.insert(name); });
  EXPECT_EQ(names.size(), 11u);
  CaseResult r;
  r.metrics.windows = {w};
  const nlohmann::json j = toJson(r);
  std::set<std::string> keys;
  for (const auto& [key, value] : j.at("windows").at(0).items()) keys.insert(key);
  EXPECT_EQ(keys, names);
}

TEST(WindowFields, EveryFieldRoundTripsThroughTheCaseJson) {
  CaseResult r;
  r.metrics.windows = {fullWindow()};
  const WindowMetrics back = caseResultFromJson(toJson(r)).metrics.windows.at(0);
  const WindowMetrics w = fullWindow();
  EXPECT_EQ(back.index, w.index);
  EXPECT_EQ(back.t_start, w.t_start);
  EXPECT_EQ(back.mu_before, w.mu_before);
  EXPECT_EQ(back.mu_after, w.mu_after);
  EXPECT_EQ(back.converged, w.converged);
  EXPECT_EQ(back.delay_s, w.delay_s);
  EXPECT_EQ(back.first_entry_s, w.first_entry_s);
  EXPECT_EQ(back.samples, w.samples);
  EXPECT_EQ(back.overestimate_s, w.overestimate_s);
  EXPECT_EQ(back.info_delay_s, w.info_delay_s);
  EXPECT_EQ(back.info_delay_unknown_tyre_s, w.info_delay_unknown_tyre_s);
}

TEST(WindowFields, TheRunsFieldsRoundTripThroughTheCaseJson) {
  CaseResult r;
  r.metrics.rmse = 0.03125;
  r.metrics.steps = 4;
  r.metrics.converged_steps = 3;
  const nlohmann::json j = toJson(r);
  int fields = 0;
  visitFields(r.metrics, [&](const char* name, const auto&) {
    EXPECT_TRUE(j.contains(name)) << name;
    ++fields;
  });
  EXPECT_EQ(fields, 4);
  const RunMetrics back = caseResultFromJson(j).metrics;
  EXPECT_EQ(back.rmse, r.metrics.rmse);
  EXPECT_FALSE(back.max_abs_error.has_value());
  EXPECT_EQ(back.steps, 4);
  EXPECT_EQ(back.converged_steps, 3);
}

TEST(WindowFields, AMissingFieldIsAnErrorNotADefault) {
  CaseResult r;
  r.metrics.windows = {fullWindow()};
  nlohmann::json j = toJson(r);
  j["windows"][0].erase("delay_s");
  EXPECT_THROW(caseResultFromJson(j), nlohmann::json::exception);
}

}  // namespace
}  // namespace motomu::harness
