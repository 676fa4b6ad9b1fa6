/// @file joint_ekf_all.cpp
/// The joint EKF with every sensor and road error state, for no, one and two stiffness scales.
#include "joint_ekf_impl.hpp"

namespace motomu::ekf {

template class JointEkfT<0, ErrorStates::kAll>;
template class JointEkfT<1, ErrorStates::kAll>;
template class JointEkfT<2, ErrorStates::kAll>;

}  // namespace motomu::ekf
