/// @file mhe_options.cpp
/// MheOptions: defaults, strict YAML reading and validation.

#include <cmath>
#include <stdexcept>

#include "motomu/mhe/mhe.hpp"
#include "motomu/models/error.hpp"

namespace motomu::mhe {

MheOptions::MheOptions() {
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
}

void MheOptions::validate(const std::string& file) const {
  auto bad = [&](const std::string& key, const std::string& what) {
    throw InputError(file, 0, key, what);
  };
  if (horizon < 1) bad("horizon", "must be >= 1");
  if (!(rate > 0.0) || !std::isfinite(rate)) bad("rate", "must be > 0");
  const MotorcycleModelSettings& m = model;
  if (!(m.sigma_ax > 0.0)) bad("sigma_ax", "must be > 0");
  if (!(m.sigma_omega > 0.0)) bad("sigma_omega", "must be > 0");
  if (!(m.q_vx > 0.0)) bad("q_vx", "must be > 0");
  if (!(m.q_omega > 0.0)) bad("q_omega", "must be > 0");
  if (!(m.q_mu > 0.0)) bad("q_mu", "must be > 0");
  if (!(m.vx_min > 0.0)) bad("vx_min", "must be > 0 (v_x > 0 is a bound of the NLP)");
  if (!(m.mu_min > 0.0 && m.mu_min < m.mu_max)) bad("mu_min", "need 0 < mu_min < mu_max");
  if (!(m.stiffness_limit > 0.0 && m.stiffness_limit < 2.785))
    bad("stiffness_limit", "must be in (0, 2.785) (RK4 stability on the real axis)");
  if (m.max_substeps < 1) bad("max_substeps", "must be >= 1");
  if (!(m.load_floor > 0.0 && m.load_floor < 0.5)) bad("load_floor", "must be in (0, 0.5)");
  if (!(mu0 >= m.mu_min && mu0 <= m.mu_max)) bad("mu0", "must lie within [mu_min, mu_max]");
  for (const auto& [key, v] : {std::pair<const char*, double>{"mu_sigma0", mu_sigma0},
                               {"vx_sigma0", vx_sigma0},
                               {"omega_sigma0", omega_sigma0},
                               {"fixed_mu_sigma", fixed_mu_sigma},
                               {"fixed_vx_sigma", fixed_vx_sigma},
                               {"fixed_omega_sigma", fixed_omega_sigma},
                               {"max_gap", max_gap},
                               {"torque_limit", torque_limit},
                               {"ax_limit", ax_limit},
                               {"omega_limit", omega_limit}}) {
    if (!(v > 0.0) || !std::isfinite(v)) bad(key, "must be > 0");
  }
  if (!(huber_delta >= 0.0) || !std::isfinite(huber_delta))
    bad("huber_delta", "must be >= 0 (0 = plain least squares)");
  if (!(v_hold >= 0.0)) bad("v_hold", "must be >= 0");
  if (!(ipopt.budget_ms >= 0.0)) bad("budget_ms", "must be >= 0 (0 = no budget)");
  try {
    ipopt.validate();
  } catch (const std::invalid_argument& e) {
    bad("ipopt", e.what());
  }
}

MheOptions MheOptions::fromConfig(const ConfigMap& map) {
  MheOptions o;
  MotorcycleModelSettings& m = o.model;
  o.horizon = map.integer("horizon", o.horizon, 1, 500);
  o.rate = map.number("rate", o.rate, 1.0, 1e4);
  o.mu_model = map.choice("mu_model", "random-walk", {"random-walk", "constant"}) == "constant"
                   ? MuModel::kConstant
                   : MuModel::kRandomWalk;
  o.mu0 = map.number("mu0", o.mu0, 0.0, 3.0);
  o.mu_sigma0 = map.number("mu_sigma0", o.mu_sigma0, 1e-6, 10.0);
  o.vx_sigma0 = map.number("vx_sigma0", o.vx_sigma0, 1e-6, 100.0);
  o.omega_sigma0 = map.number("omega_sigma0", o.omega_sigma0, 1e-6, 1000.0);
  m.sigma_ax = map.number("sigma_ax", m.sigma_ax, 1e-6, 100.0);
  m.sigma_omega = map.number("sigma_omega", m.sigma_omega, 1e-6, 100.0);
  m.q_vx = map.number("q_vx", m.q_vx, 1e-12, 1e6);
  m.q_omega = map.number("q_omega", m.q_omega, 1e-12, 1e6);
  m.q_mu = map.number("q_mu", m.q_mu, 1e-12, 100.0);
  m.vx_min = map.number("vx_min", m.vx_min, 1e-6, 10.0);
  m.mu_min = map.number("mu_min", m.mu_min, 1e-6, 3.0);
  m.mu_max = map.number("mu_max", m.mu_max, 1e-6, 3.0);
  m.stiffness_limit = map.number("stiffness_limit", m.stiffness_limit, 1e-3, 2.785);
  m.max_substeps = map.integer("max_substeps", m.max_substeps, 1, 1000);
  m.load_floor = map.number("load_floor", m.load_floor, 1e-6, 0.5);
  m.ground_force_loads = map.choice("loads", m.ground_force_loads ? "ground-force" : "acceleration",
                                    {"acceleration", "ground-force"}) == "ground-force";
  o.arrival = map.choice("arrival", "ekf", {"ekf", "fixed"}) == "fixed" ? ArrivalMode::kFixed
                                                                        : ArrivalMode::kEkf;
  o.arrival_mean = map.choice("arrival_mean", "filtered", {"filtered", "smoothed"}) == "smoothed"
                       ? ArrivalMean::kSmoothed
                       : ArrivalMean::kFiltered;
  o.fixed_mu_sigma = map.number("fixed_mu_sigma", o.fixed_mu_sigma, 1e-6, 10.0);
  o.fixed_vx_sigma = map.number("fixed_vx_sigma", o.fixed_vx_sigma, 1e-6, 100.0);
  o.fixed_omega_sigma = map.number("fixed_omega_sigma", o.fixed_omega_sigma, 1e-6, 1000.0);
  o.huber_delta = map.number("huber_delta", o.huber_delta, 0.0, 1e3);
  o.hessian = map.choice("hessian", "gauss-newton", {"gauss-newton", "exact"}) == "exact"
                  ? HessianMode::kExact
                  : HessianMode::kGaussNewton;
  o.warm_start_duals = map.choice("warm_start", o.warm_start_duals ? "primal-dual" : "primal",
                                  {"primal", "primal-dual"}) == "primal-dual";
  o.max_gap = map.number("max_gap", o.max_gap, 1e-6, 1e3);
  o.torque_limit = map.number("torque_limit", o.torque_limit, 1.0, 1e6);
  o.v_hold = map.number("v_hold", o.v_hold, 0.0, 100.0);
  o.ax_limit = map.number("ax_limit", o.ax_limit, 1e-3, 1e4);
  o.omega_limit = map.number("omega_limit", o.omega_limit, 1e-3, 1e5);
  o.ipopt.budget_ms = map.number("budget_ms", o.ipopt.budget_ms, 0.0, 1e4);
  if (map.has("ipopt")) {
    const ConfigMap ip = map.map("ipopt");
    IpoptOptions& i = o.ipopt;
    i.tol = ip.number("tol", i.tol, 1e-14, 1.0);
    i.acceptable_tol = ip.number("acceptable_tol", i.acceptable_tol, 1e-14, 1e3);
    i.acceptable_iter = ip.integer("acceptable_iter", i.acceptable_iter, 0, 1000);
    i.max_iter = ip.integer("max_iter", i.max_iter, 1, 10000);
    i.mu_init = ip.number("mu_init", i.mu_init, 1e-14, 1e3);
    i.mu_strategy = ip.choice("mu_strategy", i.mu_strategy, {"monotone", "adaptive"});
    i.bound_push = ip.number("bound_push", i.bound_push, 1e-14, 1.0);
    i.warm_start_bound_push =
        ip.number("warm_start_bound_push", i.warm_start_bound_push, 1e-14, 1.0);
    i.warm_start_mult_bound_push =
        ip.number("warm_start_mult_bound_push", i.warm_start_mult_bound_push, 1e-14, 1.0);
    i.bound_mult_init_method =
        ip.choice("bound_mult_init_method", i.bound_mult_init_method, {"constant", "mu-based"});
    i.mumps_mem_percent = ip.integer("mumps_mem_percent", i.mumps_mem_percent, 0, 100000);
    i.reoptimize = ip.boolean("reoptimize", i.reoptimize);
    i.print_level = ip.integer("print_level", i.print_level, 0, 12);
    ip.finish();
  } else {
    map.allow("ipopt");
  }
  o.validate(map.file());
  return o;
}

}  // namespace motomu::mhe
