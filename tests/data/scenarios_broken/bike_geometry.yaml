duration: 10
bike: bad_bike_geometry.yaml
