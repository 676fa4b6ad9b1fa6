#pragma once
/// @file sample.hpp
/// What an estimator is fed: one measurement sample of a production bike (no truth). The
/// estimator contract (estimator.hpp), the simulated sensors and the measured logs share it.

namespace motomu {

/// One measurement sample as a production bike provides it. NaN = not measured this step.
struct Sample {
  double t = 0.0;       ///< s
  double T1 = 0.0;      ///< front (brake) torque, N m (< 0 braking)
  double T2 = 0.0;      ///< rear (drive) torque, N m (> 0 driving)
  double ax = 0.0;      ///< longitudinal acceleration, m/s^2
  double omega1 = 0.0;  ///< front wheel speed, rad/s
  double omega2 = 0.0;  ///< rear wheel speed, rad/s
};

}  // namespace motomu
