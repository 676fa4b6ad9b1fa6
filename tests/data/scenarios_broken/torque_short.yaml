duration: 10
manoeuvre:
  type: torque_csv
  file: torque_short.csv
