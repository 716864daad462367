# Pierson-Moskowitz (the paper's eq. 38).
defaults:
  - pm_schema
  - _self_
