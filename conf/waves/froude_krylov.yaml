# PM sea, Hs = 3 m, acting on yaw through the froude_krylov model (shipmc/waves.py).
defaults:
  - waves_schema
  - spectrum: pm
  - _self_
Hs: 3.0
chi_deg: 45.0
yaw_model: froude_krylov
