/// @file estimator_options.cpp
/// The shared estimator options: their table, checks and reader.
#include "motomu/estimation/estimator_options.hpp"

#include "motomu/core/error.hpp"
#include "motomu/estimation/estimator_options_reader.hpp"

namespace motomu {

const OptionTable<EstimatorOptions>& estimatorOptionTable() {
  using O = EstimatorOptions;
  constexpr OptionScale kLin = OptionScale::kLinear, kLog = OptionScale::kLog;
  static const OptionTable<O> table = {
      realOption<O>("mu0", &O::mu0, 1e-3, 3.0, kLin),
      realOption<O>("mu_sigma0", &O::mu_sigma0, 1e-6, 10.0, kLog),
      realOption<O>("vx_sigma0", &O::vx_sigma0, 1e-6, 100.0, kLog),
      realOption<O>("omega_sigma0", &O::omega_sigma0, 1e-6, 1000.0, kLog),
      realOption<O>("q_vx", &O::q_vx, 1e-12, 1e6, kLog),
      realOption<O>("q_omega", &O::q_omega, 1e-12, 1e6, kLog),
      realOption<O>("q_mu", &O::q_mu, 1e-12, 100.0, kLog),
      realOption<O>("sigma_ax", &O::sigma_ax, 1e-6, 100.0, kLog),
      realOption<O>("sigma_omega1", &O::sigma_omega1, 1e-6, 100.0, kLog),
      realOption<O>("sigma_omega2", &O::sigma_omega2, 1e-6, 100.0, kLog),
      realOption<O>("mu_lower", &O::mu_lower, 1e-3, 3.0, kLin),
      realOption<O>("mu_upper", &O::mu_upper, 1e-3, 3.0, kLin),
      realOption<O>("ax_limit", &O::ax_limit, 1.0, 1e4, kLog),
      realOption<O>("omega_limit", &O::omega_limit, 1.0, 1e5, kLog),
      realOption<O>("torque_limit", &O::torque_limit, 1.0, 1e6, kLog),
      realOption<O>("v_hold", &O::v_hold, 0.0, 100.0, kLin),
      realOption<O>("max_gap", &O::max_gap, 1e-5, 100.0, kLog),
      realOption<O>("load_floor", &O::load_floor, 1e-3, 0.45, kLin),
      realOption<O>("stiffness_limit", &O::stiffness_limit, 1e-3, 2.78, kLin),
      integerOption<O>("max_substeps", &O::max_substeps, 1, 1000),
  };
  return table;
}

const OptionTable<SlipStiffnessOptions>& slipStiffnessOptionTable() {
  using O = SlipStiffnessOptions;
  constexpr OptionScale kLin = OptionScale::kLinear, kLog = OptionScale::kLog;
  static const OptionTable<O> table = {
      realOption<O>("sigma0", &O::sigma0, 1e-4, 1.0, kLog),
      realOption<O>("q", &O::q, 1e-12, 1.0, kLog),
      realOption<O>("min", &O::min, 0.05, 0.999, kLin),
      realOption<O>("max", &O::max, 1.001, 10.0, kLin),
      realOption<O>("learned_sigma", &O::learned_sigma, 1e-6, 1.0, kLog),
      realOption<O>("linear_utilisation", &O::linear_utilisation, 0.01, 1.0, kLin),
  };
  return table;
}

const OptionTable<ErrorStateOptions>& errorStateOptionTable() {
  using O = ErrorStateOptions;
  constexpr OptionScale kLog = OptionScale::kLog;
  static const OptionTable<O> table = {
      realOption<O>("sigma0", &O::sigma0, 1e-4, 10.0, kLog),
      realOption<O>("q", &O::q, 1e-12, 10.0, kLog),
      realOption<O>("learn_below", &O::learn_below, 0.01, O::kAlwaysLearnt, kLog),
  };
  return table;
}

std::array<std::pair<const char*, ErrorStateOptions*>, 4> errorStateBlocks(EstimatorOptions& o) {
  return {{{"ax_offset", &o.ax_offset},
           {"grade", &o.grade},
           {"radius_scale", &o.radius_scale},
           {"torque_scale", &o.torque_scale}}};
}

std::array<std::pair<const char*, const ErrorStateOptions*>, 4> errorStateBlocks(
    const EstimatorOptions& o) {
  return {{{"ax_offset", &o.ax_offset},
           {"grade", &o.grade},
           {"radius_scale", &o.radius_scale},
           {"torque_scale", &o.torque_scale}}};
}

std::vector<NumericOption> errorStateNumericOptions() {
  std::vector<NumericOption> all;
  for (const auto& [key, block] : errorStateBlocks(EstimatorOptions{})) {
    for (const NumericOption& o : numericOptions(errorStateOptionTable(), std::string(key) + ".")) {
      all.push_back(o);
    }
  }
  return all;
}

std::optional<OptionViolation> checkEstimatorOptions(const EstimatorOptions& o) {
  if (auto v = checkRanges(estimatorOptionTable(), o)) return v;
  if (auto v = checkRanges(slipStiffnessOptionTable(), o.slip_stiffness)) {
    v->key = "slip_stiffness." + v->key;
    return v;
  }
  for (const auto& [key, block] : errorStateBlocks(o)) {
    if (auto v = checkRanges(errorStateOptionTable(), *block)) {
      v->key = std::string(key) + "." + v->key;
      return v;
    }
  }
  if (!(o.mu_upper > o.mu_lower))
    return OptionViolation{"mu_upper", "must be greater than mu_lower"};
  if (!(o.mu0 >= o.mu_lower && o.mu0 <= o.mu_upper)) {
    return OptionViolation{"mu0", "must lie inside [mu_lower, mu_upper]"};
  }
  return std::nullopt;
}

void throwOptionViolation(const OptionViolation& v) {
  throw InputError("", 0, "options." + v.key, v.what);
}

namespace {
/// The `mode` key of an option block: fixed | estimate (Mode has kFixed and kEstimate).
template <class Mode>
Mode readFixedOrEstimate(const ConfigMap& block, Mode current) {
  const std::string fallback = current == Mode::kEstimate ? "estimate" : "fixed";
  return block.choice("mode", fallback, {"fixed", "estimate"}) == "estimate" ? Mode::kEstimate
                                                                             : Mode::kFixed;
}
}  // namespace

void readEstimatorOptions(const ConfigMap& map, EstimatorOptions* o) {
  if (map.has("mu_min")) map.fail("mu_min", "renamed: the lower bound of mu_max is mu_lower");
  if (map.has("mu_max")) map.fail("mu_max", "renamed: the upper bound of mu_max is mu_upper");
  readOptions(map, estimatorOptionTable(), o);
  o->loads =
      map.choice("loads", o->loads == LoadLaw::kGroundForce ? "ground-force" : "acceleration",
                 {"acceleration", "ground-force"}) == "ground-force"
          ? LoadLaw::kGroundForce
          : LoadLaw::kAcceleration;
  if (map.has("slip_stiffness")) {
    const ConfigMap k = map.map("slip_stiffness");
    SlipStiffnessOptions& so = o->slip_stiffness;
    so.mode = readFixedOrEstimate(k, so.mode);
    so.per_tyre = k.boolean("per_tyre", so.per_tyre);
    readOptions(k, slipStiffnessOptionTable(), &so);
    k.finish();
  } else {
    map.allow("slip_stiffness");
  }
  for (const auto& [key, block] : errorStateBlocks(*o)) {
    if (map.has(key)) {
      const ConfigMap a = map.map(key);
      block->mode = readFixedOrEstimate(a, block->mode);
      readOptions(a, errorStateOptionTable(), block);
      a.finish();
    } else {
      map.allow(key);
    }
  }
}

}  // namespace motomu
