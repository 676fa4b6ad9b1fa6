duration: 2
manoeuvre:
  type: torque_csv
  file: torque_nan.csv
