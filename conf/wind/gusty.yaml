# A fresh breeze on the beam (Beaufort 5, 10 m/s mean) with Harris-spectrum gusts.
defaults:
  - /schema/wind/wind_schema@_here_
  - _self_
speed: 10.0
