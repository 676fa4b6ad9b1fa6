# motomu fit --simplified --scenario benchmarks/scenarios/paper_sawtooth.yaml --tyres own --law full --stride 10 --out data/tyres/simplified_sport_tourer.yaml
# simplified MF fitted to the full MF over the loads and slips of benchmarks/scenarios/paper_sawtooth.yaml (mu_max reference 1.36867)
# front: 9601 points, |mu error| rms 0.0114 -> 0.0009, max 0.0474 -> 0.0061 (FTOL_REACHED, 8 iterations)
#   e_drive kept at the start value (no points that identify it)
# rear: 9601 points, |mu error| rms 0.0037 -> 0.0003, max 0.0132 -> 0.0012 (FTOL_REACHED, 7 iterations)
#   e_brake kept at the start value (no points that identify it)
same_tyres: false
front:
  stiffness_law: full
  c: 1.6064000000000001
  e_drive: -0.0033348400000000008
  e_brake: 0.38533679757767492
  fz0: 1100
  kx1: 26.203993066963548
  kx2: -7.1740246265762462
  kx3: 0.44530332922969668
  lkx: 1
rear:
  stiffness_law: full
  c: 1.6064000000000001
  e_drive: 0.12373503522658942
  e_brake: 0.055934840000000006
  fz0: 1600
  kx1: 26.029462516093474
  kx2: -6.6454470742390637
  kx3: 0.42172469316833211
  lkx: 1
