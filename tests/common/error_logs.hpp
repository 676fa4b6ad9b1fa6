#pragma once
/// @file error_logs.hpp
/// Shared by the error-state tests of the EKF and the MHE: paper_sawtooth logs with a
/// rolling-radius and a brake-torque error of the plant.
#include <string>

#include "motomu/log/log.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"

namespace motomu::test {

/// The first `duration` s of paper_sawtooth, with `errors` a rear rolling radius 1 % small and
/// brake pads 15 % grippier than the bike believes (logged T_1 = 1.15 x the wheel's).
inline MeasurementLog radiusAndBrakeErrorLog(double duration, bool errors) {
  Scenario sc = Scenario::fromYamlFile(std::string(MOTOMU_DATA_DIR) +
                                       "/benchmarks/scenarios/paper_sawtooth.yaml");
  sc.duration = duration;
  if (errors) {
    sc.radius_error.rear = -0.01;
    sc.sensors.torque_error.front_gain = 1.15;
  }
  return simulate(sc).log;
}

}  // namespace motomu::test
