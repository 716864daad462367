# PM sea, Hs = 3 m (the paper's case) at 45 deg, acting on yaw as an equivalent rudder angle of
# 6 deg per m of elevation: calibrated so that the paper's controller needs a rudder of about
# +-15 deg, as the paper reports (docs/model.md, Two seas). These are the schema's defaults.
defaults:
  - /schema/waves/waves_schema@_here_
  - spectrum: pm
  - _self_
