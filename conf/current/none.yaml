# No current.
defaults:
  - current_schema
  - _self_
speed_m_s: 0.0
