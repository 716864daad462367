# Wave filter between the sensors and the autopilot: notch (shipmc/control/wavefilter.py).
defaults:
  - /schema/wave_filter/wave_filter_schema@_here_
  - _self_
kind: notch
