/// @file mhe_runner_random_walk_all.cpp
/// The MHE runners with mu_max as a random walk, with sensor and road errors (no, one and two
/// stiffness scales).
#include "mhe_runner_impl.hpp"

namespace motomu::mhe::detail {

template std::unique_ptr<MheEstimator::Impl> makeRunner<true, MheErrors::kAll>(
    const EstimatorModel& model, const MheOptions& o);

}  // namespace motomu::mhe::detail
