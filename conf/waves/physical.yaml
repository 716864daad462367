# The physical sea (shipmc/environment/sea.py): PM, Hs = 3 m, travelling towards chi_deg from north (NED; on
# the paper's track, whose mean course is north, the angle to the mean course; 0 following,
# 180 head seas), acting through the hull (waves.sea: conf/waves/sea/hull.yaml): the hull's
# first-order yaw response and mean drift from its hydrodynamic database (waves.sea.hydro=ship:
# the ship's own, else the Froude-scaled S175 of Fossen's MSS, shipmc/environment/hydro.py; =box: the closed
# forms), the WF yaw added to the low-frequency motion; second-order drift (mean and slowly
# varying) in yaw and in sway, the sway through the hull's inertia (waves.sea.sway_inertia,
# clarke.DriftSway: T_v = 23 s for YULONG); encounter from the ship's position and heading.
defaults:
  - /schema/waves/waves_schema@_here_
  - spectrum: pm
  - sea: hull
  - _self_
yaw_model: none   # no calibrated yaw forcing: the waves act through the hull
chi_deg: 135.0
