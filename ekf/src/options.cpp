/// @file options.cpp
/// EkfOptions: defaults, option tables, checks and the config reader.
#include "motomu/ekf/options.hpp"

#include "motomu/estimation/estimator_options_reader.hpp"

namespace motomu::ekf {

EkfOptions EkfOptions::defaults(EkfVariant variant) {
  EkfOptions o;
  if (variant == EkfVariant::kSwitching) {
    o.q_omega = 0.2;
    o.q_mu = 0.01;
    o.sigma_ax = 0.1;
  }
  return o;
}

const OptionTable<EkfOptions>& EkfOptions::table(EkfVariant variant) {
  using O = EkfOptions;
  constexpr OptionScale kLin = OptionScale::kLinear, kLog = OptionScale::kLog;
  static const OptionTable<O> joint = {
      realOption<O>("mu_sigma_max", &O::mu_sigma_max, 1e-6, 10.0, kLog),
      realOption<O>("gate_chi2", &O::gate_chi2, 0.0, 1e6, kLin),
      integerOption<O>("gate_reset", &O::gate_reset, 0, 1000000),
      realOption<O>("lock_slip", &O::lock_slip, 0.01, 10.0, kLog),
  };
  static const OptionTable<O> switching = [] {
    OptionTable<O> t = joint;
    t.push_back(realOption<O>("torque_on", &O::torque_on, 0.0, 1e5, kLin));
    t.push_back(realOption<O>("torque_off", &O::torque_off, 0.0, 1e5, kLin));
    t.push_back(realOption<O>("switch_hold", &O::switch_hold, 0.0, 10.0, kLin));
    return t;
  }();
  return variant == EkfVariant::kSwitching ? switching : joint;
}

std::vector<NumericOption> EkfOptions::numericOptions(EkfVariant variant) {
  std::vector<NumericOption> all = motomu::numericOptions(estimatorOptionTable());
  for (const NumericOption& o : motomu::numericOptions(table(variant))) all.push_back(o);
  if (variant == EkfVariant::kJoint) {
    for (const NumericOption& o :
         motomu::numericOptions(slipStiffnessOptionTable(), "slip_stiffness.")) {
      all.push_back(o);
    }
    for (const NumericOption& o : errorStateNumericOptions()) all.push_back(o);
  }
  return all;
}

std::optional<OptionViolation> EkfOptions::firstViolation(EkfVariant variant) const {
  if (auto v = checkEstimatorOptions(*this)) return v;
  if (auto v = checkRanges(table(variant), *this)) return v;
  if (gate_chi2 > 0.0 && gate_chi2 < 1.0) {
    return OptionViolation{"gate_chi2",
                           "must be 0 (off) or >= 1 (a gate below 1 sigma rejects good data)"};
  }
  if (torque_off > torque_on) return OptionViolation{"torque_off", "must not exceed torque_on"};
  if (variant == EkfVariant::kSwitching && slip_stiffness.mode != StiffnessMode::kFixed) {
    return OptionViolation{"slip_stiffness.mode",
                           "ekf-paper is the paper's filter and presumes the tyres' stiffness: "
                           "only 'fixed' (estimate it with ekf or mhe)"};
  }
  if (variant == EkfVariant::kSwitching) {
    for (const auto& [key, block] : errorStateBlocks(*this)) {
      if (block->mode != AxOffsetMode::kFixed) {
        return OptionViolation{std::string(key) + ".mode",
                               "ekf-paper is the paper's filter: only 'fixed' (the joint ekf "
                               "estimates the sensor and road errors)"};
      }
    }
  }
  return std::nullopt;
}

void EkfOptions::validate(EkfVariant variant) const {
  if (auto v = firstViolation(variant)) throwOptionViolation(*v);
}

EkfOptions EkfOptions::fromConfig(const ConfigMap& map, EkfVariant variant) {
  EkfOptions o = defaults(variant);
  readEstimatorOptions(map, &o);
  readOptions(map, table(variant), &o);
  o.hold_random_walk = map.boolean("hold_random_walk", o.hold_random_walk);
  if (variant == EkfVariant::kSwitching) {
    o.free_wheel_inertia = map.boolean("free_wheel_inertia", o.free_wheel_inertia);
  }
  if (auto v = o.firstViolation(variant)) failOption(map, *v);
  return o;
}

}  // namespace motomu::ekf
