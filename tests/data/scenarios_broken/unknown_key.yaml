initial_speed: 20
duraton: 10
