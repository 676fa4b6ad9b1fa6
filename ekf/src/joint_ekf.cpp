/// @file joint_ekf.cpp
/// Picks the joint EKF variant for the options (makeJointEkf); the variants are instantiated in
/// joint_ekf_{none,ax_offset,all}.cpp.
#include <memory>

#include "motomu/ekf/friction_ekf.hpp"

namespace motomu::ekf {

ErrorStates errorStates(const EstimatorOptions& options) {
  if (options.estimatesErrorsBeyondOffset()) return ErrorStates::kAll;
  return options.estimatesAnyError() ? ErrorStates::kAxOffset : ErrorStates::kNone;
}

namespace {
template <ErrorStates E>
std::unique_ptr<Estimator> makeJoint(const EstimatorModel& model, const EkfOptions& options) {
  switch (options.slip_stiffness.count()) {
    case 1:
      return std::make_unique<JointEkfT<1, E>>(model, options);
    case 2:
      return std::make_unique<JointEkfT<2, E>>(model, options);
    default:
      return std::make_unique<JointEkfT<0, E>>(model, options);
  }
}
}  // namespace

std::unique_ptr<Estimator> makeJointEkf(const EstimatorModel& model, const EkfOptions& options) {
  switch (errorStates(options)) {
    case ErrorStates::kAll:
      return makeJoint<ErrorStates::kAll>(model, options);
    case ErrorStates::kAxOffset:
      return makeJoint<ErrorStates::kAxOffset>(model, options);
    default:
      return makeJoint<ErrorStates::kNone>(model, options);
  }
}

}  // namespace motomu::ekf
