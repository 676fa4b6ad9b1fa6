duration: 30
friction:
  - {t: 0, lambda_mux: 0}
