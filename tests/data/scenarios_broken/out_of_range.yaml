duration: 10
initial_speed: 500
