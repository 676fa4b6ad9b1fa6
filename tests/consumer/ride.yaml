# The logger description of ride.csv (docs/log_import.md): a made-up 1 s ride at 200 Hz rows, the
# torques at 100 Hz, for the C++ example read_log.cpp (its numbers are no friction result).
rate: 200
time: {column: Time_ms, unit: ms}
signals:
  ax:     {column: AccX, unit: g}
  omega1: {column: WheelFront, unit: km/h, radius: 0.30}
  omega2: {column: RearPulses, unit: Hz, pulses_per_revolution: 48}
  T1:     {column: BrakeTorque, unit: kN m}
  T2:     {column: EngineTorqueAtWheel, unit: N m}
