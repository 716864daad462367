# A fresh breeze on the beam (Beaufort 5, 10 m/s mean) with Harris-spectrum gusts.
defaults:
  - /schema/wind/wind_schema@_here_
  - _self_
speed_m_s: 10.0
gamma_deg: 90.0
gusts: true
