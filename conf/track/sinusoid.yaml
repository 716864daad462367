# The paper's track y_d = 300 sin(0.0004 pi x) [m].
defaults:
  - /schema/track/sinusoid_schema@_here_
  - _self_
amplitude: 300.0
wavelength: 5000.0
