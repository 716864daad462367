# No wind.
defaults:
  - /schema/wind/wind_schema@_here_
  - _self_
