/// @file slow_options.cpp
/// SlowParameterOptions: defaults, strict YAML reading and validation.

#include <cmath>
#include <string>

#include "motomu/core/option_reader.hpp"
#include "motomu/estimation/estimator_options_reader.hpp"
#include "motomu/mhe/mhe.hpp"
#include "motomu/mhe/motorcycle_model.hpp"
#include "motomu/mhe/slow_parameters.hpp"

namespace motomu::mhe {

namespace {
constexpr int kMaxNodes = 2000;  ///< nodes of the longest span, (window_s + period_s) rate
}  // namespace

SlowParameterOptions::SlowParameterOptions() {
  static_cast<EstimatorOptions&>(*this) = mheDefaults();
  slip_stiffness.mode = StiffnessMode::kEstimate;
  slip_stiffness.per_tyre = true;
  // A solve starts from the previous one (shifted by period_s). tol 1 on the (whitened) cost
  // gradient moves k by ~1/40000 at its curvature (sigma_k ~ 0.005); tighter, the IRLS
  // weights of the Huber increments converge only linearly and solves ran into max_iter
  // (docs/two_timescale.md). mu_init 1e-8: no barrier reduction needed (no bound is active
  // in normal operation).
  ipopt.tol = 1.0;
  ipopt.acceptable_tol = 1.0;
  ipopt.acceptable_iter = 2;
  ipopt.max_iter = 30;
  ipopt.mu_init = 1e-8;
  ipopt.mu_strategy = "monotone";
  ipopt.bound_push = 1e-3;
  ipopt.warm_start_bound_push = 1e-6;
  ipopt.warm_start_mult_bound_push = 1e-6;
  ipopt.mumps_mem_percent = 5;
  ipopt.bound_mult_init_method = "mu-based";
  ipopt.reoptimize = true;
  ipopt.budget_ms = 0.0;  // deterministic: max_iter bounds a solve, never the clock
  // tol on the whitened cost's own gradient: Ipopt's gradient-based scaling divides the cost by
  // up to 1e5 after a poor start (new data, a friction step), and a solve then stopped
  // "acceptable" far from the minimum (k 10 % off, docs/two_timescale.md).
  ipopt.nlp_scaling_method = "none";
  ipopt.print_level = 0;
}

const OptionTable<SlowParameterOptions>& SlowParameterOptions::table() {
  using O = SlowParameterOptions;
  constexpr OptionScale kLin = OptionScale::kLinear, kLog = OptionScale::kLog;
  static const OptionTable<O> t = {
      realOption<O>("window_s", &O::window_s, 0.5, 120.0, kLog),
      realOption<O>("period_s", &O::period_s, 0.01, 120.0, kLog),
      realOption<O>("rate", &O::rate, 1.0, 1000.0, kLog),
      integerOption<O>("stride", &O::stride, 1, 1000),
      realOption<O>("min_window_s", &O::min_window_s, 0.05, 120.0, kLog),
      realOption<O>("mu_huber_delta", &O::mu_huber_delta, 0.0, 1e3, kLin),
      realOption<O>("huber_delta", &O::huber_delta, 0.0, 1e3, kLin),
      realOption<O>("trend_sigma0", &O::trend_sigma0, 1e-6, 1.0, kLog),
      realOption<O>("trend_q", &O::trend_q, 1e-14, 1.0, kLog),
      realOption<O>("trend_bound", &O::trend_bound, 1e-5, 0.1, kLog),
      realOption<O>("forgetting_s", &O::forgetting_s, 0.0, 1e3, kLin),
      realOption<O>("mu_change_threshold", &O::mu_change_threshold, 0.0, 2.0, kLin),
      realOption<O>("mu_change_lookback_s", &O::mu_change_lookback_s, 0.01, 10.0, kLog),
      realOption<O>("mu_change_sigma_scale", &O::mu_change_sigma_scale, 1.0, 1e3, kLog),
      realOption<O>("vx_min", &O::vx_min, 1e-6, 10.0, kLog),
  };
  return t;
}

std::vector<NumericOption> SlowParameterOptions::numericOptions() {
  std::vector<NumericOption> all = motomu::numericOptions(estimatorOptionTable());
  for (const NumericOption& o : motomu::numericOptions(table())) all.push_back(o);
  for (const NumericOption& o : motomu::numericOptions(MheOptions::ipoptTable(), "ipopt.")) {
    all.push_back(o);
  }
  for (const NumericOption& o :
       motomu::numericOptions(slipStiffnessOptionTable(), "slip_stiffness.")) {
    if (o.key != "slip_stiffness.linear_utilisation") all.push_back(o);
  }
  for (const NumericOption& o : errorStateNumericOptions()) {
    if (o.key.rfind("grade.", 0) != 0 && o.key.find(".learn_below") == std::string::npos) {
      all.push_back(o);
    }
  }
  return all;
}

std::optional<OptionViolation> SlowParameterOptions::firstViolation() const {
  if (auto v = checkEstimatorOptions(*this)) return v;
  if (auto v = checkRanges(table(), *this)) return v;
  if (auto v = checkRanges(MheOptions::ipoptTable(), ipopt)) {
    v->key = "ipopt." + v->key;
    return v;
  }
  if (!(load_floor > 0.0 && load_floor < 0.5)) {
    return OptionViolation{"load_floor", "must be in (0, 0.5)"};
  }
  if (!(min_window_s <= window_s)) {
    return OptionViolation{"min_window_s", "must not exceed window_s"};
  }
  if (!(period_s <= window_s)) return OptionViolation{"period_s", "must not exceed window_s"};
  const double nodes = std::ceil((window_s + period_s) * rate);
  if (nodes > kMaxNodes) {
    return OptionViolation{
        "window_s", "(window_s + period_s) x rate = " + std::to_string(static_cast<long>(nodes)) +
                        " nodes; at most " + std::to_string(kMaxNodes)};
  }
  if (stiffness_trend && trend_bound * (window_s + period_s) >= slip_stiffness.min) {
    return OptionViolation{"trend_bound",
                           "trend_bound x (window_s + period_s) must stay below "
                           "slip_stiffness.min (k stays positive over the window)"};
  }
  if (!slip_stiffness.per_tyre) {
    return OptionViolation{"slip_stiffness.per_tyre",
                           "the slow estimator estimates k_1 and k_2 (per_tyre: true)"};
  }
  if (slip_stiffness.linear_utilisation != SlipStiffnessOptions{}.linear_utilisation) {
    return OptionViolation{"slip_stiffness.linear_utilisation",
                           "not an option of the slow estimator (its window separates k from "
                           "mu_max with mu_max a state of every node)"};
  }
  if (grade.mode == AxOffsetMode::kEstimate) {
    return OptionViolation{"grade.mode",
                           "the road grade is no slow unknown (it changes within metres): "
                           "estimate it in the fast estimator"};
  }
  for (const auto& [key, block] : errorStateBlocks(*this)) {
    if (block->learn_below != ErrorStateOptions::kAlwaysLearnt) {
      return OptionViolation{std::string(key) + ".learn_below",
                             "not an option of the slow estimator (its window fits theta_s from "
                             "all its samples)"};
    }
  }
  bool any = estimatesStiffness();
  for (int i = 0; i < theta::kErrorCount; ++i) any = any || estimatesError(i);
  if (!any) {
    return OptionViolation{"slip_stiffness.mode",
                           "nothing to estimate: set slip_stiffness, ax_offset, radius_scale or "
                           "torque_scale to mode: estimate"};
  }
  try {
    ipopt.validate();
  } catch (const std::invalid_argument& e) {
    return OptionViolation{"ipopt", e.what()};
  }
  if (ipopt.budget_ms != 0.0) {
    return OptionViolation{"ipopt.budget_ms", "the slow estimator has no wall-clock budget"};
  }
  return std::nullopt;
}

void SlowParameterOptions::validate() const {
  if (auto v = firstViolation()) throwOptionViolation(*v);
}

SlowParameterOptions SlowParameterOptions::fromConfig(const ConfigMap& map) {
  SlowParameterOptions o;
  readEstimatorOptions(map, &o);
  readOptions(map, table(), &o);
  o.mu_huber_newton = map.boolean("mu_huber_newton", o.mu_huber_newton);
  o.stiffness_trend = map.boolean("stiffness_trend", o.stiffness_trend);
  if (map.has("ipopt")) {
    const ConfigMap ip = map.map("ipopt");
    IpoptOptions& i = o.ipopt;
    readOptions(ip, MheOptions::ipoptTable(), &i);
    i.mu_strategy = ip.choice("mu_strategy", i.mu_strategy, {"monotone", "adaptive"});
    i.bound_mult_init_method =
        ip.choice("bound_mult_init_method", i.bound_mult_init_method, {"constant", "mu-based"});
    i.reoptimize = ip.boolean("reoptimize", i.reoptimize);
    i.nlp_scaling_method =
        ip.choice("nlp_scaling_method", i.nlp_scaling_method, {"gradient-based", "none"});
    ip.finish();
  } else {
    map.allow("ipopt");
  }
  if (auto v = o.firstViolation()) failOption(map, *v);
  map.finish();
  return o;
}

}  // namespace motomu::mhe
