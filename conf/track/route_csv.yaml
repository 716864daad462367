# A user route from a CSV of waypoints (columns x_m, y_m); track.path=my_route.csv to use yours.
defaults:
  - /schema/track/route_csv_schema@_here_
  - _self_
path: ${shipmc_conf:}/track/example_route.csv
turn_radius: 600.0
