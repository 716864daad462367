# The paper's track y_d = 300 sin(0.0004 pi x) [m] (the defaults).
defaults:
  - /schema/track/sinusoid_schema@_here_
  - _self_
