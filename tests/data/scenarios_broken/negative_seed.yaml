duration: 10
seed: -3
