# A straight 20 km leg heading north.
defaults:
  - route_schema
  - _self_
waypoints: [[0.0, 0.0], [20000.0, 0.0]]
