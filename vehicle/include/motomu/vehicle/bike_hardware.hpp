#pragma once
/// @file bike_hardware.hpp
/// What a bike file may say beyond the planar model (BikeParameters): the drivetrain and the
/// brake calipers, which `motomu import` needs to turn a logger's engine torque, gear and
/// brake-line pressures into wheel torques (docs/log_import.md). Both are optional blocks of
/// the bike file (data/bikes/*.yaml); BikeParameters::fromYamlFile checks them too.

#include <string>
#include <vector>

namespace motomu {

/// The drivetrain between crank and rear wheel (optional in a bike file; `motomu import`
/// uses it for drive torque from engine torque). The overall ratio of gear g (crank turns
/// per rear-wheel turn) is
///   i_g = primary_ratio * gear_ratios[g - 1] * final_ratio,
/// and the rear-wheel drive torque of an engine torque T_e is T_2 = efficiency * i_g * T_e.
struct Drivetrain {
  double primary_ratio = 0.0;       ///< -, crank / gearbox input shaft (1 .. 4)
  std::vector<double> gear_ratios;  ///< -, gearbox input / output, gear 1 first, decreasing
  double final_ratio = 0.0;         ///< -, gearbox output / rear wheel (1 .. 6)
  double efficiency = 1.0;          ///< -, torque efficiency crank -> wheel (0.5 .. 1; 1 lossless)

  /// True when the bike file gave a drivetrain (at least one gear).
  bool present() const { return !gear_ratios.empty(); }
  /// i_g = primary_ratio * gear_ratios[g - 1] * final_ratio.
  /// @throws std::out_of_range for a gear outside 1 .. gear_ratios.size().
  double overallRatio(int gear) const;
};

/// One wheel's disc brake (optional in a bike file; `motomu import` uses it for brake torque
/// from line pressure). The brake torque of a line pressure p (Pa) is
///   T_brake = p * piston_area * pad_friction * effective_radius * 2 * discs
/// (2: a pad on each face of a disc; piston_area: the pistons pressing one pad).
struct BrakeCaliper {
  double piston_area = 0.0;   ///< m^2, total area of the pistons pressing one pad (1e-4 .. 5e-3)
  double pad_friction = 0.0;  ///< -, pad-disc friction coefficient (0.1 .. 0.8)
  double effective_radius = 0.0;  ///< m, disc radius of the pad's centre of pressure (0.03 .. 0.25)
  int discs = 1;                  ///< discs on the wheel, each with a caliper (1 or 2)

  /// True when the bike file gave this caliper.
  bool present() const { return piston_area > 0.0; }
  /// dT/dp = piston_area * pad_friction * effective_radius * 2 * discs, N m per Pa.
  double torquePerPascal() const {
    return piston_area * pad_friction * effective_radius * 2.0 * discs;
  }
  /// Assumption used when a bike file has no front caliper: twin 320 mm discs, four-piston
  /// radial calipers with 2 x 32 mm pistons per pad (piston_area 1.608e-3 m^2), pad friction
  /// 0.45, effective radius 0.140 m (40.5 N m per bar). Typical of sport and touring bikes, not
  /// of a measured one (docs/log_import.md).
  static BrakeCaliper assumedFront();
  /// Assumption used when a bike file has no rear caliper: one 250 mm disc, a floating
  /// caliper with one 34 mm piston (piston_area 9.079e-4 m^2), pad friction 0.40, effective
  /// radius 0.105 m (7.6 N m per bar).
  static BrakeCaliper assumedRear();
};

/// The optional blocks of a bike file. Keys (strict; values outside the ranges are errors):
///   drivetrain: {primary_ratio: 1 .. 4, gear_ratios: [gear 1 first, each 0.4 .. 5, strictly
///                decreasing, 1 .. 8 gears, primary x gear x final in 1.5 .. 40],
///                final_ratio: 1 .. 6, efficiency: 0.5 .. 1 (default 1)}
///   brakes: {front: CALIPER, rear: CALIPER}, CALIPER = {piston_area: 1e-4 .. 5e-3 m^2,
///            pad_friction: 0.1 .. 0.8, effective_radius: 0.03 .. 0.25 m and below the wheel's
///            rolling radius, discs: 1 | 2 (default 1)}
struct BikeHardware {
  Drivetrain drivetrain;     ///< empty: the file has no `drivetrain:`
  BrakeCaliper brake_front;  ///< zero: no `brakes: {front: ...}`
  BrakeCaliper brake_rear;   ///< zero: no `brakes: {rear: ...}`

  /// Reads the `drivetrain:` and `brakes:` blocks of a bike file (the other keys are
  /// BikeParameters'; the whole file is checked with BikeParameters::fromYamlFile first).
  /// Throws InputError naming the file, line and key.
  static BikeHardware fromYamlFile(const std::string& path);
};

}  // namespace motomu
