duration: 10
bike: no_such_bike.yaml
