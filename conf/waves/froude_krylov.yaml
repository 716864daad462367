# PM sea, Hs = 3 m at 45 deg, acting on yaw through the froude_krylov model (shipmc/environment/waves.py).
defaults:
  - /schema/waves/waves_schema@_here_
  - spectrum: pm
  - _self_
yaw_model: froude_krylov
