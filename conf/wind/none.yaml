# No wind.
defaults:
  - /schema/wind/wind_schema@_here_
  - _self_
speed_m_s: 0.0
