# PM sea, Hs = 3 m (the paper's case), acting on yaw as an equivalent rudder angle of
# 6 deg per m of elevation: calibrated so that the paper's controller needs a rudder of about
# +-15 deg, as the paper reports (docs/model.md).
defaults:
  - /schema/waves/waves_schema@_here_
  - spectrum: pm
  - _self_
Hs: 3.0
chi_deg: 45.0
yaw_model: equivalent_rudder
rudder_deg_per_m: 6.0
