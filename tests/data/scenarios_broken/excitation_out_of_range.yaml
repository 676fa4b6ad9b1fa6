duration: 10
manoeuvre:
  type: sawtooth
  excitation: 1.5
