duration: 10
manoeuvre: sawtooth
