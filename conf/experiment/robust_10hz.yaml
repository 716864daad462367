# @package _global_
# The robust ESO-BFTSM as a 10 Hz digital autopilot (zero-order hold, discrete ESO):
#   shipmc experiment=robust_10hz [start=offset] [ship.rate_max_deg_s=3]
defaults:
  - override /controller: eso_bftsm_robust
sim:
  mode: sampled
  Ts: 0.1
  dt: 0.1
