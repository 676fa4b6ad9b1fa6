#pragma once
/// @file estimator_options_reader.hpp
/// Reading the options every estimator shares from a config's `options:` mapping. Parsing code
/// only: include it from .cpp files, never from a math header.

#include "motomu/core/option_reader.hpp"
#include "motomu/estimation/estimator_options.hpp"

namespace motomu {

/// Reads the shared keys (estimatorOptionTable() and `loads`) into *o; refuses the former
/// names of the bounds (mu_min, mu_max) with the new ones.
void readEstimatorOptions(const ConfigMap& map, EstimatorOptions* o);

}  // namespace motomu
