# PM sea, Hs = 3 m, acting on yaw through the mean_drift model (shipmc/waves.py).
defaults:
  - /schema/waves/waves_schema@_here_
  - spectrum: pm
  - _self_
Hs: 3.0
chi_deg: 45.0
yaw_model: mean_drift
