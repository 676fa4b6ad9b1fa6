#pragma once
/// @file summary.hpp
/// Aggregation of case results into the suite summary (the `summary.json` schema of issue 5;
/// every rule in docs/harness.md). Deterministic: the same case results give the same summary
/// apart from the timing keys listed in kTimingKeys.

#include <nlohmann/json.hpp>
#include <vector>

#include "motomu/harness/results.hpp"

namespace motomu::harness {

/// Keys whose values are wall-clock measurements (differ between runs of the same suite).
/// Everything else in the summary depends only on the suite and its inputs.
inline const std::vector<std::string> kTimingKeys = {
    "update_us", "solve_update_us", "real_time_factor", "compute_s", "wall_time_s",
    "jobs",      "cost_breakdown"};

/// Builds the summary. `results` must hold exactly one result per case id (in any order).
/// Throws std::invalid_argument when a case is missing or duplicated.
nlohmann::ordered_json buildSummary(const RunInfo& info, std::vector<CaseResult> results,
                                    double wall_time_s, int jobs);

/// A copy of the summary without the timing keys (for identity comparisons).
nlohmann::ordered_json stripTiming(const nlohmann::ordered_json& summary);

/// Sorts results by id and checks they cover every case of `info` exactly once.
std::vector<CaseResult> orderResults(const RunInfo& info, std::vector<CaseResult> results);

}  // namespace motomu::harness
