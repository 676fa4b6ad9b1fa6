# The logger example's bike: the shipped sport tourer (data/bikes/sport_tourer.yaml) with a
# drivetrain and a front brake caliper (planar, longitudinal dynamics only).
#
# Source: V. Cossalter, "Motorcycle Dynamics", 2nd ed. (2006), Table 7.2 "sport touring
# motorcycle" data set (overall values with rider). Only the quantities the planar three-DOF
# model needs are used; see docs/plant.md for the model and its conventions.
#
#   c.g. convention: cg_to_rear = b, the horizontal distance of the overall c.g. from the rear
#   contact point; a = wheelbase - b from the front contact; cg_height = h above the ground.
name: sport-tourer
mass: 270.0            # kg, overall mass with rider (vehicle alone 195 kg)
wheelbase: 1.448       # m, p
cg_to_rear: 0.688      # m, b (with rider; vehicle alone 0.722)
cg_height: 0.640       # m, h (with rider; vehicle alone 0.482)
inertia_front: 0.600   # kg m^2, front wheel spin inertia I_1
inertia_rear: 0.800    # kg m^2, rear wheel spin inertia I_2
radius_front: 0.294    # m, front rolling radius r_1
radius_rear: 0.299     # m, rear rolling radius r_2
# Aerodynamic drag area C_D A of the same table (0.467 m^2). The table's centre of pressure
# height (0.350 m) is not modelled: drag acts at the c.g. height (motorcycle.hpp), which shifts
# about 0.5 * 1.2 * 0.467 * 25^2 * (0.64 - 0.35) / 1.448 = 35 N of load at 25 m/s.
drag_area: 0.467       # m^2
air_density: 1.2       # kg/m^3 (20 C, sea level)
# Rolling resistance coefficient: not part of the table; 0.015 is a typical value for motorcycle
# tyres at about 2.5 bar on dry asphalt (empirical laws of the form f = c0 + c1/p + c2 v^2/p,
# e.g. in Cossalter ch. 2, give 0.015-0.02 at road speeds). Treated as speed independent.
rolling_resistance: 0.015
gravity: 9.81          # m/s^2
# Drivetrain: the same assumed ratios as data/bikes/sport_tourer.yaml (overall ratio of gear g
# = primary_ratio * gear_ratios[g-1] * final_ratio).
drivetrain:
  primary_ratio: 1.6
  gear_ratios: [2.8, 2.0, 1.6, 1.35, 1.17, 1.04]
  final_ratio: 2.8
  efficiency: 1.0          # lossless, as the simulated torque is the wheel's
# Front brake caliper of this (example) bike: twin discs, 2 x 32 mm pistons per pad. Brake
# torque = p * piston_area * pad_friction * effective_radius * 2 * discs (38.7 N m per bar).
# The rear caliper is left out on purpose: the import then uses its documented assumption
# and says so in its summary.
brakes:
  front: {piston_area: 1.608e-3, pad_friction: 0.43, effective_radius: 0.140, discs: 2}
