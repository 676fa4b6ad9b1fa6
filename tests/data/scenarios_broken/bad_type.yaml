initial_speed: 20
step: 0.001
duration: fast
