# Pierson-Moskowitz (the paper's eq. 38).
defaults:
  - /schema/waves/spectrum/pm_schema@_here_
  - _self_
