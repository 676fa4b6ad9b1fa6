duration: 10
manoeuvre:
  type: zigzag
