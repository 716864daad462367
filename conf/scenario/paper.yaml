# @package _global_
# The paper's idealisation (Ning et al. 2021): the calibrated sea (an equivalent rudder of 6 deg
# per m of elevation at a fixed encounter angle), true-state feedback, continuous-time control,
# a 10 deg/s steering gear (the paper's gains diverge at 3 deg/s), ESO-BFTSM with the paper's
# gains. docs/paper.md reproduces the paper with it. Everything else is conf/config.yaml's.
defaults:
  - override /ship: yulong_paper      # YULONG with alpha = 30 s^3, as the paper's simulation read it
  - override /controller: eso_bftsm   # the paper's gains (conf/controller/eso_bftsm.yaml)
  - override /tuning: none            # every controller with its own (the paper's) gains
  - override /waves: equivalent_rudder
  - override /sensors: ideal
  - override /wave_filter: none
sim:
  mode: continuous
  duration: 600.0   # the paper's run, scored from t = 0
  # the largest step within 1 % of a dt = 0.01 s reference on every metric and replicate
  # (python -m pipelines.bench --accuracy: worst 0.4 % at 0.25 s, 1.6 % at 0.4 s)
  dt: 0.25
ship:
  rate_max_deg_s: 10.0
metrics:
  run_in: 0.0
autopilot:   # the paper's autopilot has no deadband
  yaw_deadband_deg: 0.0
  rudder_deadband_deg: 0.0
