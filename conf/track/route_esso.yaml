# conf/track/route.yaml scaled to Esso Osaka (conf/experiment/esso_osaka.yaml): waypoints, turn radius
# and projection window x 325 / 126, so the turns are 6.35 ship lengths in radius as on YULONG.
defaults:
  - /track/route@_here_
  - _self_
waypoints: [[0.0, 0.0], [7738.10, 0.0], [12896.83, 5158.73], [20634.92, 5158.73], [25793.65, -2579.37]]
turn_radius: 2063.49
window: 2579.37
