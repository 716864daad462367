# Typical merchant-ship sensors [choice, docs/model.md, Sensors]: a FOG-class heading sensor whose
# 0.1 deg error is slow (Gauss-Markov over 600 s) with 0.01 deg of white output noise, its rate of
# turn to 0.002 deg/s white (angle random walk at 10 Hz; shipmc/control/sensors.py); GNSS at 1 Hz whose error is mostly slow: a Gauss-Markov 1.4 m per
# axis over 300 s plus 0.3 m white (about 1.5 m in all; shipmc/control/sensors.py: Soundy et al. 2020,
# Wilson's measured autocorrelations), and its Doppler ground velocity (speed and course over
# ground) to 0.05 m/s white plus 0.02 m/s over 60 s per axis (u-blox NEO-M8 data sheet; the slow
# part a choice); no compass bias. The autopilot fuses position and velocity in its position filter
# (a Kalman filter, shipmc/control/navigation.py) and takes the ground velocity from it.
defaults:
  - /schema/sensors/sensors_schema@_here_
  - _self_
heading_std_deg: 0.01
heading_gm_std_deg: 0.1
heading_gm_tau: 600.0
rate_std_deg_s: 0.002
position_std: 0.3
position_period: 1.0
position_gm_std: 1.4
position_gm_tau: 300.0
position_filter_wn: 0.05
velocity: true
velocity_std: 0.05
velocity_gm_std: 0.02
velocity_gm_tau: 60.0
