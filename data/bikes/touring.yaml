# Second bike: a large, heavy touring-class motorcycle with rider.
#
# Source: the motorcycle data set of R. S. Sharp, "Vibrational modes of motorcycles and their
# design parameter sensitivities", Proc. IMechE Int. Conf. Vehicle NVH and Refinement (1994),
# as distributed with The MathWorks' SimMechanics motorcycle demo ("The Sharp 1994 bike model",
# motorcycle model definition file by G. D. Wood, 2002). The overall mass and c.g. are computed
# here from that file's body masses and mass-centre coordinates (rear wheel centre at x = 0):
#   front steer body 13.1 kg (1.165, 0.869 m), front suspension 17.5 kg (1.539, 0.318),
#   main frame incl. lower rider 209.6 kg (0.680, 0.532), front wheel 25.6 kg (1.539, 0.318),
#   rear wheel 25.6 kg (0.000, 0.321), rider upper body 44.5 kg (0.600, 1.190)
#   -> m = 335.9 kg, b = 0.7467 m, h = 0.5888 m (x, height above ground).
# Wheelbase: front wheel centre at x = 1.539 m. Spin inertias Ifwy, Irwy; radii fwrad, rwrad;
# drag area CDA of the same file. The source does not name the machine class; "touring" here
# means the size class (336 kg with rider, 1.54 m wheelbase: Gold Wing / R 1200 RT territory).
name: touring
mass: 335.9            # kg, overall with rider
wheelbase: 1.539       # m
cg_to_rear: 0.7467     # m, b
cg_height: 0.5888      # m, h
inertia_front: 0.58    # kg m^2
inertia_rear: 0.74     # kg m^2
radius_front: 0.319    # m
radius_rear: 0.321     # m
drag_area: 0.312       # m^2, CDA of the source (its lift area CLA = 0.114 m^2 is not modelled)
air_density: 1.2       # kg/m^3
rolling_resistance: 0.015   # not in the source; same assumption as sport_tourer.yaml
gravity: 9.81          # m/s^2
