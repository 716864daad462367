# Wave filter between the sensors and the autopilot: kalman (shipmc/wavefilter.py).
defaults:
  - /schema/wave_filter/wave_filter_schema@_here_
  - _self_
kind: kalman
