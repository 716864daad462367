# Ideal sensors: the autopilot reads the true total motion (all noise 0).
defaults:
  - /schema/sensors/sensors_schema@_here_
  - _self_
