#pragma once
/// @file register.hpp
#include "motomu/estimation/estimator_factory.hpp"

namespace motomu::mhe {
/// Registers "mhe" with its option parser.
void registerEstimators(EstimatorRegistry& registry);
}  // namespace motomu::mhe
