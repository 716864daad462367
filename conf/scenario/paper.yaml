# @package _global_
# The paper's idealisation (Ning et al. 2021): the calibrated sea (an equivalent rudder of 6 deg
# per m of elevation at a fixed encounter angle), true-state feedback, continuous-time control,
# a 10 deg/s steering gear (the paper's gains diverge at 3 deg/s). docs/paper.md reproduces the
# paper with it.
defaults:
  - override /waves: equivalent_rudder
  - override /sensors: ideal
  - override /wave_filter: none
sim:
  mode: continuous
ship:
  rate_max_deg_s: 10.0
