/// @file joint_ekf_ax_offset.cpp
/// The joint EKF with the accelerometer offset state, for no, one and two stiffness scales.
#include "joint_ekf_impl.hpp"

namespace motomu::ekf {

template class JointEkfT<0, ErrorStates::kAxOffset>;
template class JointEkfT<1, ErrorStates::kAxOffset>;
template class JointEkfT<2, ErrorStates::kAxOffset>;

}  // namespace motomu::ekf
