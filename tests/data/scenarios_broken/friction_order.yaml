duration: 30
friction:
  - {t: 0, lambda_mux: 1.0}
  - {t: 20, lambda_mux: 0.5}
  - {t: 10, lambda_mux: 1.0}
