duration: 10
sensors:
  noise:
    ax: 0.05
    omgea1: 0.1
