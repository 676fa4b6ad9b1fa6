duration: 10
step: 0.001
sensors:
  rate: 300
