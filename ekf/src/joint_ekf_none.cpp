/// @file joint_ekf_none.cpp
/// The joint EKF without sensor or road error states, for no, one and two stiffness scales.
#include "joint_ekf_impl.hpp"

namespace motomu::ekf {

template class JointEkfT<0, ErrorStates::kNone>;
template class JointEkfT<1, ErrorStates::kNone>;
template class JointEkfT<2, ErrorStates::kNone>;

}  // namespace motomu::ekf
