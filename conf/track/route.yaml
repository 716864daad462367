# A waypoint route with circular-arc fillets at the turns.
defaults:
  - /schema/track/route_schema@_here_
  - _self_
waypoints: [[0.0, 0.0], [3000.0, 0.0], [5000.0, 2000.0], [8000.0, 2000.0], [10000.0, -1000.0]]
turn_radius: 800.0
