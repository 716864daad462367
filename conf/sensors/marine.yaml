# Typical merchant-ship sensors [choice, docs/model.md, Sensors]: gyrocompass 0.1 deg (1 sigma white
# noise), rate gyro 0.02 deg/s, GNSS 1.5 m per axis at 1 Hz; no compass bias.
defaults:
  - /schema/sensors/sensors_schema@_here_
  - _self_
heading_std_deg: 0.1
rate_std_deg_s: 0.02
position_std: 1.5
position_period: 1.0
