# @package _global_
# The physical sea's first pass (before issue #26), for comparison only (python -m pipelines.seacheck):
# quasi-static sway drift, the box's closed forms, white compass and GNSS noise and no position filter, the
# low-pass wave filter, no autopilot deadbands, YULONG's cubic term read as 30 s^3. The controllers
# keep the gains tuned on the default sea: a comparison of seas, not a ranking of controllers.
waves:
  sea:
    sway_inertia: false
    hydro: box
sensors:
  heading_std_deg: 0.1
  heading_gm_std_deg: 0.0
  rate_std_deg_s: 0.02
  position_std: 1.5
  position_gm_std: 0.0
  position_filter_wn: 0.0
wave_filter:
  model: lowpass
autopilot:
  yaw_deadband_deg: 0.0
  rudder_deadband_deg: 0.0
ship:
  alpha: 30.0
