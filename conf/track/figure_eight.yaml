# Lemniscate of Gerono x = a sin t, y = (a/2) sin 2t, a = 3 km, one lap (the defaults).
defaults:
  - /schema/track/figure_eight_schema@_here_
  - _self_
