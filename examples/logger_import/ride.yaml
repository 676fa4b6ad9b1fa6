# Description of ride.csv (docs/log_import.md, "Worked example"): which column is which
# signal, in which unit; the drivetrain and the front caliper come from bike.yaml.
rate: 1000                # Hz: the estimators' rate (the logger's fastest channels: 500 Hz)
max_hold: 0.06            # s: the 20 Hz gear and clutch channels are held 50 ms
bike: bike.yaml           # relative to this file
time: {column: "Time [ms]", unit: ms}
signals:
  ax:     {column: "AccX [g]", unit: g}
  omega1: {column: "WheelSpdF [km/h]", unit: km/h}            # radius: bike.yaml's front
  omega2: {column: "WheelPulseR [Hz]", unit: Hz, teeth: 48}   # omega = 2 pi f / teeth
  T1:     {brake_pressure: "BrkPressF [bar]", unit: bar}      # bike.yaml's front caliper
  T2:
    engine_torque: "EngTorque [Nm]"                           # x the engaged gear's ratio
    unit: N m
    gear: {column: "Gear"}                                    # 0 = neutral
    clutch: {column: "Clutch", open_above: 0.5}               # 1 = lever pulled
    rear_brake: {brake_pressure: "BrkPressR [bar]", unit: bar}  # caliper: the assumption
