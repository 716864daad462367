# A straight 20 km leg heading north.
defaults:
  - /schema/track/route_schema@_here_
  - _self_
waypoints: [[0.0, 0.0], [20000.0, 0.0]]
