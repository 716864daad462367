# PM sea, Hs = 3 m at 45 deg, acting on yaw through the mean_drift model (shipmc/environment/waves.py).
defaults:
  - /schema/waves/waves_schema@_here_
  - spectrum: pm
  - _self_
yaw_model: mean_drift
