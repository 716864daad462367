# Lemniscate of Gerono x = a sin t, y = (a/2) sin 2t, a = 3 km.
defaults:
  - /schema/track/figure_eight_schema@_here_
  - _self_
size: 3000.0
laps: 1.0
