/// @file options.cpp
#include "motomu/ekf/options.hpp"

#include <utility>

#include "motomu/models/error.hpp"

namespace motomu::ekf {

namespace {
/// The first violated cross-field rule as (key, message), or an empty key.
std::pair<std::string, std::string> firstViolation(const EkfOptions& o) {
  auto positive = [](double v) { return v > 0.0 && v < 1e300; };
  auto nonNegative = [](double v) { return v >= 0.0 && v < 1e300; };
  const std::pair<const char*, double> pos[] = {
      {"mu_sigma0", o.mu_sigma0},       {"vx_sigma0", o.vx_sigma0},
      {"omega_sigma0", o.omega_sigma0}, {"sigma_ax", o.sigma_ax},
      {"sigma_omega1", o.sigma_omega1}, {"sigma_omega2", o.sigma_omega2},
      {"mu_sigma_max", o.mu_sigma_max}, {"torque_limit", o.torque_limit},
      {"max_gap", o.max_gap},           {"stiffness_limit", o.stiffness_limit},
      {"lock_slip", o.lock_slip},       {"ax_limit", o.ax_limit},
      {"omega_limit", o.omega_limit}};
  for (const auto& [key, v] : pos) {
    if (!positive(v)) return {key, "must be a positive finite number"};
  }
  const std::pair<const char*, double> nonneg[] = {{"q_vx", o.q_vx},
                                                   {"q_omega", o.q_omega},
                                                   {"q_mu", o.q_mu},
                                                   {"gate_chi2", o.gate_chi2},
                                                   {"v_hold", o.v_hold},
                                                   {"torque_on", o.torque_on},
                                                   {"torque_off", o.torque_off},
                                                   {"switch_hold", o.switch_hold}};
  for (const auto& [key, v] : nonneg) {
    if (!nonNegative(v)) return {key, "must be a non-negative finite number"};
  }
  if (!(o.mu_min > 0.0)) return {"mu_min", "must be > 0"};
  if (!(o.mu_max > o.mu_min)) return {"mu_max", "must be greater than mu_min"};
  if (!(o.mu0 >= o.mu_min && o.mu0 <= o.mu_max)) {
    return {"mu0", "must lie inside [mu_min, mu_max]"};
  }
  if (o.q_vx <= 0.0) return {"q_vx", "must be > 0 (keeps the covariance positive definite)"};
  if (o.q_omega <= 0.0) {
    return {"q_omega", "must be > 0 (keeps the covariance positive definite)"};
  }
  if (o.gate_chi2 > 0.0 && o.gate_chi2 < 1.0) {
    return {"gate_chi2", "must be 0 (off) or >= 1 (a gate below 1 sigma rejects good data)"};
  }
  if (o.stiffness_limit > 2.78) {
    return {"stiffness_limit", "must be <= 2.78 (RK4 is unstable beyond h lambda = 2.785)"};
  }
  if (o.max_substeps < 1 || o.max_substeps > 1000) {
    return {"max_substeps", "must be in [1, 1000]"};
  }
  if (o.gate_reset < 0) return {"gate_reset", "must be >= 0"};
  if (o.torque_off > o.torque_on) return {"torque_off", "must not exceed torque_on"};
  return {"", ""};
}
}  // namespace

void EkfOptions::validate(const std::string& file) const {
  const auto [key, what] = firstViolation(*this);
  if (!key.empty()) throw InputError(file, 0, key, what);
}

EkfOptions EkfOptions::defaults(bool paper) {
  EkfOptions o;
  if (paper) {
    o.q_omega = 0.2;
    o.q_mu = 0.01;
    o.sigma_ax = 0.1;
  }
  return o;
}

EkfOptions EkfOptions::fromConfig(const ConfigMap& map, bool paper) {
  EkfOptions o = defaults(paper);
  const double big = 1e12;
  o.mu0 = map.number("mu0", o.mu0, 0.0, 10.0);
  o.mu_sigma0 = map.number("mu_sigma0", o.mu_sigma0, 1e-6, 10.0);
  o.vx_sigma0 = map.number("vx_sigma0", o.vx_sigma0, 1e-6, 100.0);
  o.omega_sigma0 = map.number("omega_sigma0", o.omega_sigma0, 1e-6, 1000.0);
  o.q_vx = map.number("q_vx", o.q_vx, 1e-12, big);
  o.q_omega = map.number("q_omega", o.q_omega, 1e-12, big);
  o.q_mu = map.number("q_mu", o.q_mu, 0.0, 100.0);
  o.mu_sigma_max = map.number("mu_sigma_max", o.mu_sigma_max, 1e-6, 10.0);
  o.sigma_ax = map.number("sigma_ax", o.sigma_ax, 1e-6, 1000.0);
  o.sigma_omega1 = map.number("sigma_omega1", o.sigma_omega1, 1e-6, 1000.0);
  o.sigma_omega2 = map.number("sigma_omega2", o.sigma_omega2, 1e-6, 1000.0);
  o.mu_min = map.number("mu_min", o.mu_min, 1e-3, 10.0);
  o.mu_max = map.number("mu_max", o.mu_max, 1e-3, 10.0);
  o.gate_chi2 = map.number("gate_chi2", o.gate_chi2, 0.0, 1e6);
  o.gate_reset = map.integer("gate_reset", o.gate_reset, 0, 1000000);
  o.ax_limit = map.number("ax_limit", o.ax_limit, 1.0, 1e4);
  o.omega_limit = map.number("omega_limit", o.omega_limit, 1.0, 1e5);
  o.torque_limit = map.number("torque_limit", o.torque_limit, 1.0, 1e6);
  o.v_hold = map.number("v_hold", o.v_hold, 0.0, 100.0);
  o.lock_slip = map.number("lock_slip", o.lock_slip, 0.01, 10.0);
  o.hold_random_walk = map.boolean("hold_random_walk", o.hold_random_walk);
  o.max_gap = map.number("max_gap", o.max_gap, 1e-5, 100.0);
  o.stiffness_limit = map.number("stiffness_limit", o.stiffness_limit, 1e-3, 2.78);
  o.max_substeps = map.integer("max_substeps", o.max_substeps, 1, 1000);
  if (paper) {
    o.torque_on = map.number("torque_on", o.torque_on, 0.0, 1e5);
    o.torque_off = map.number("torque_off", o.torque_off, 0.0, 1e5);
    o.free_wheel_inertia = map.boolean("free_wheel_inertia", o.free_wheel_inertia);
    o.switch_hold = map.number("switch_hold", o.switch_hold, 0.0, 10.0);
  }
  const auto [key, what] = firstViolation(o);
  if (!key.empty()) map.fail(key, what);
  return o;
}

}  // namespace motomu::ekf
