# No current.
defaults:
  - /schema/current/current_schema@_here_
  - _self_
speed_m_s: 0.0
