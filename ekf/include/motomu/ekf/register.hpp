#pragma once
/// @file register.hpp
#include "motomu/estimation/estimator_factory.hpp"

namespace motomu::ekf {
/// Registers "ekf-paper" and "ekf" with their option parsers.
void registerEstimators(EstimatorRegistry& registry);
}  // namespace motomu::ekf
