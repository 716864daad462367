# The physical sea (shipmc/sea.py): PM, Hs = 3 m, travelling towards chi_deg from north (NED; on
# the paper's track, whose mean course is north, the angle to the mean course; 0 following,
# 180 head seas). First-order wave yaw from the hull's Froude-Krylov moment through its yaw
# inertia, added to the low-frequency motion; second-order drift (mean and slowly varying) in yaw
# and sway acting on the manoeuvring model; encounter from the ship's position and heading.
defaults:
  - /schema/waves/waves_schema@_here_
  - spectrum: pm
  - _self_
yaw_model: physical
chi_deg: 135.0
