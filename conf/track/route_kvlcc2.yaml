# conf/track/route.yaml scaled to KVLCC2 (conf/experiment/kvlcc2_simman.yaml): waypoints, turn radius
# and projection window x 320 / 126, so the turns are 6.35 ship lengths in radius as on YULONG.
defaults:
  - /track/route@_here_
  - _self_
waypoints: [[0.0, 0.0], [7619.05, 0.0], [12698.41, 5079.37], [20317.46, 5079.37], [25396.83, -2539.68]]
turn_radius: 2031.75
window: 2539.68
