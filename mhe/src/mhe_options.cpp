/// @file mhe_options.cpp
/// MheOptions: defaults, strict YAML reading and validation.

#include <cmath>
#include <stdexcept>

#include "motomu/estimation/estimator_options_reader.hpp"
#include "motomu/mhe/mhe.hpp"
#include "motomu/mhe/motorcycle_model.hpp"

namespace motomu::mhe {

MheOptions::MheOptions() {
  static_cast<EstimatorOptions&>(*this) = mheDefaults();
  // Ipopt settings chosen by measurement on paper_sawtooth (docs/mhe.md).
  ipopt.tol = 1e-1;
  ipopt.acceptable_tol = 1e-1;
  ipopt.acceptable_iter = 2;
  ipopt.max_iter = 30;
  ipopt.mu_init = 1e-6;
  ipopt.mu_strategy = "monotone";
  ipopt.bound_push = 1e-3;
  ipopt.warm_start_bound_push = 1e-6;
  ipopt.warm_start_mult_bound_push = 1e-6;
  ipopt.mumps_mem_percent = 5;
  ipopt.bound_mult_init_method = "mu-based";
  ipopt.reoptimize = true;
  ipopt.budget_ms = 8.0;
  ipopt.print_level = 0;
  // Ceres' sparse Cholesky: faster than the dense one at every window length measured
  // (micro_mhe, N = 5 / 10 / 20; docs/mhe.md "Solving with Ceres").
  ceres.linear_solver = "sparse-normal-cholesky";
  // TinySolver on the compressed blocks with the step-size stop at 1e-6: 2.7x the speed of
  // the trust-region path at N = 5, mu_max within 1.3e-4 at the 99th percentile of the
  // converged optimum (docs/mhe.md "Solving with Ceres").
  ceres.minimizer = "tiny";
  ceres.parameter_tolerance = 1e-6;
}

const OptionTable<MheOptions>& MheOptions::table() {
  using O = MheOptions;
  constexpr OptionScale kLin = OptionScale::kLinear, kLog = OptionScale::kLog;
  static const OptionTable<O> t = {
      integerOption<O>("horizon", &O::horizon, 1, 500),
      integerOption<O>("jump_period", &O::jump_period, 1, 1000),
      realOption<O>("rate", &O::rate, 1.0, 1e4, kLog),
      realOption<O>("vx_min", &O::vx_min, 1e-6, 10.0, kLog),
      realOption<O>("fixed_mu_sigma", &O::fixed_mu_sigma, 1e-6, 10.0, kLog),
      realOption<O>("fixed_vx_sigma", &O::fixed_vx_sigma, 1e-6, 100.0, kLog),
      realOption<O>("fixed_omega_sigma", &O::fixed_omega_sigma, 1e-6, 1000.0, kLog),
      realOption<O>("huber_delta", &O::huber_delta, 0.0, 1e3, kLin),
      realOption<O>("jump_threshold", &O::jump_threshold, 0.0, 1e4, kLin),
      realOption<O>(
          "budget_ms", [](O& o) -> double& { return o.ipopt.budget_ms; }, 0.0, 1e4, kLin),
  };
  return t;
}

const OptionTable<IpoptOptions>& MheOptions::ipoptTable() {
  using I = IpoptOptions;
  constexpr OptionScale kLog = OptionScale::kLog;
  static const OptionTable<I> t = {
      realOption<I>("tol", &I::tol, 1e-14, 1.0, kLog),
      realOption<I>("acceptable_tol", &I::acceptable_tol, 1e-14, 1e3, kLog),
      integerOption<I>("acceptable_iter", &I::acceptable_iter, 0, 1000),
      integerOption<I>("max_iter", &I::max_iter, 1, 10000),
      realOption<I>("mu_init", &I::mu_init, 1e-14, 1e3, kLog),
      realOption<I>("bound_push", &I::bound_push, 1e-14, 1.0, kLog),
      realOption<I>("warm_start_bound_push", &I::warm_start_bound_push, 1e-14, 1.0, kLog),
      realOption<I>("warm_start_mult_bound_push", &I::warm_start_mult_bound_push, 1e-14, 1.0, kLog),
      integerOption<I>("mumps_mem_percent", &I::mumps_mem_percent, 0, 100000),
      integerOption<I>("print_level", &I::print_level, 0, 12),
  };
  return t;
}

const OptionTable<CeresOptions>& MheOptions::ceresTable() {
  using C = CeresOptions;
  constexpr OptionScale kLog = OptionScale::kLog;
  static const OptionTable<C> t = {
      integerOption<C>("max_iterations", &C::max_iterations, 1, 10000),
      realOption<C>("function_tolerance", &C::function_tolerance, 1e-16, 1.0, kLog),
      realOption<C>("gradient_tolerance", &C::gradient_tolerance, 1e-16, 1.0, kLog),
      realOption<C>("parameter_tolerance", &C::parameter_tolerance, 1e-16, 1.0, kLog),
  };
  return t;
}

std::vector<NumericOption> MheOptions::numericOptions() {
  std::vector<NumericOption> all = motomu::numericOptions(estimatorOptionTable());
  for (const NumericOption& o : motomu::numericOptions(table())) all.push_back(o);
  for (const NumericOption& o : motomu::numericOptions(ipoptTable(), "ipopt.")) all.push_back(o);
  for (const NumericOption& o : motomu::numericOptions(ceresTable(), "ceres.")) all.push_back(o);
  for (const NumericOption& o :
       motomu::numericOptions(slipStiffnessOptionTable(), "slip_stiffness.")) {
    all.push_back(o);
  }
  for (const NumericOption& o : errorStateNumericOptions()) all.push_back(o);
  return all;
}

std::optional<OptionViolation> MheOptions::firstViolation() const {
  if (auto v = checkEstimatorOptions(*this)) return v;
  if (auto v = checkRanges(table(), *this)) return v;
  if (auto v = checkRanges(ipoptTable(), ipopt)) {
    v->key = "ipopt." + v->key;
    return v;
  }
  if (auto v = checkRanges(ceresTable(), ceres)) {
    v->key = "ceres." + v->key;
    return v;
  }
  if (!(load_floor > 0.0 && load_floor < 0.5)) {
    return OptionViolation{"load_floor", "must be in (0, 0.5)"};
  }
  if (jump_threshold > 0.0 && mu_model != MuModel::kRandomWalk) {
    return OptionViolation{"jump_threshold",
                           "needs mu_model: random-walk (the test replaces the node state mu_max)"};
  }
  for (const auto& [key, block] : errorStateBlocks(*this)) {
    if (block->learn_below != ErrorStateOptions::kAlwaysLearnt) {
      return OptionViolation{std::string(key) + ".learn_below",
                             "not an MHE option (the window fits its errors from all its samples; "
                             "the joint ekf has it)"};
    }
  }
  try {
    ipopt.validate();
  } catch (const std::invalid_argument& e) {
    return OptionViolation{"ipopt", e.what()};
  }
  try {
    ceres.validate();
  } catch (const std::invalid_argument& e) {
    return OptionViolation{"ceres", e.what()};
  }
  return std::nullopt;
}

void MheOptions::validate() const {
  if (auto v = firstViolation()) throwOptionViolation(*v);
}

MheOptions MheOptions::fromConfig(const ConfigMap& map) {
  MheOptions o;
  readEstimatorOptions(map, &o);
  readOptions(map, table(), &o);
  o.mu_model = map.choice("mu_model", "random-walk", {"random-walk", "constant"}) == "constant"
                   ? MuModel::kConstant
                   : MuModel::kRandomWalk;
  o.arrival = map.choice("arrival", "ekf", {"ekf", "fixed"}) == "fixed" ? ArrivalMode::kFixed
                                                                        : ArrivalMode::kEkf;
  o.arrival_mean = map.choice("arrival_mean", "filtered", {"filtered", "smoothed"}) == "smoothed"
                       ? ArrivalMean::kSmoothed
                       : ArrivalMean::kFiltered;
  o.hessian = map.choice("hessian", "gauss-newton", {"gauss-newton", "exact"}) == "exact"
                  ? HessianMode::kExact
                  : HessianMode::kGaussNewton;
  o.warm_start_duals = map.choice("warm_start", o.warm_start_duals ? "primal-dual" : "primal",
                                  {"primal", "primal-dual"}) == "primal-dual";
  if (map.has("ipopt")) {
    const ConfigMap ip = map.map("ipopt");
    IpoptOptions& i = o.ipopt;
    readOptions(ip, ipoptTable(), &i);
    i.mu_strategy = ip.choice("mu_strategy", i.mu_strategy, {"monotone", "adaptive"});
    i.bound_mult_init_method =
        ip.choice("bound_mult_init_method", i.bound_mult_init_method, {"constant", "mu-based"});
    i.reoptimize = ip.boolean("reoptimize", i.reoptimize);
    ip.finish();
  } else {
    map.allow("ipopt");
  }
  o.solver = map.choice("solver", "ipopt", {"ipopt", "ceres"}) == "ceres" ? NlpBackend::kCeres
                                                                          : NlpBackend::kIpopt;
  o.jump_accumulate = map.boolean("jump_accumulate", o.jump_accumulate);
  o.jump_solver = map.choice("jump_solver", "ceres", {"ipopt", "ceres"}) == "ceres"
                      ? NlpBackend::kCeres
                      : NlpBackend::kIpopt;
  if (map.has("ceres")) {
    const ConfigMap cm = map.map("ceres");
    readOptions(cm, ceresTable(), &o.ceres);
    o.ceres.linear_solver =
        cm.choice("linear_solver", o.ceres.linear_solver,
                  {"dense-qr", "dense-normal-cholesky", "sparse-normal-cholesky"});
    o.ceres.minimizer = cm.choice("minimizer", o.ceres.minimizer, {"trust-region", "tiny"});
    cm.finish();
  } else {
    map.allow("ceres");
  }
  if (auto v = o.firstViolation()) failOption(map, *v);
  return o;
}

}  // namespace motomu::mhe
