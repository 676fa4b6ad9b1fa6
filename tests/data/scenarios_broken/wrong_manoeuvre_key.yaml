duration: 10
manoeuvre:
  type: coast_down
  excitation: 0.8
