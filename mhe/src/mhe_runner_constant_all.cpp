/// @file mhe_runner_constant_all.cpp
/// The MHE runners with mu_max constant over the window, with sensor and road errors (no, one and two
/// stiffness scales).
#include "mhe_runner_impl.hpp"

namespace motomu::mhe::detail {

template std::unique_ptr<MheEstimator::Impl> makeRunner<false, MheErrors::kAll>(
    const EstimatorModel& model, const MheOptions& o);

}  // namespace motomu::mhe::detail
