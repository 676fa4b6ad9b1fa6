#pragma once
/// @file estimator_types.hpp
/// What each registered estimator type is, for help texts (the Python module's docstrings,
/// docs/python.md): a one-line description beside the numeric option table its config reader
/// checks (EstimatorRegistry::numericOptions, core/option_table.hpp).
#include <string>
#include <vector>

#include "motomu/core/option_table.hpp"

namespace motomu {

/// One registered estimator type.
struct EstimatorTypeInfo {
  std::string type;         ///< the config's `type:`
  std::string description;  ///< one line: what it is, where it is documented
  /// Built around inner estimator configs (`inner:`, `fast:`) with its own option blocks;
  /// no numeric option table (numeric_options empty).
  bool wrapper = false;
  /// The numeric `options:` keys with their ranges: estimatorRegistry().numericOptions(type).
  std::vector<NumericOption> numeric_options;
};

/// Every type of estimatorRegistry(), in the order of EstimatorRegistry::types().
/// @throws std::logic_error naming a registered type that has no description here (a new
///   type must say what it is before the module can list it).
std::vector<EstimatorTypeInfo> estimatorTypes();

}  // namespace motomu
