# @package _global_
# The default problem on KVLCC2's plant checked against SIMMAN 2008 (conf/ship/kvlcc2_simman.yaml:
# the MMG truth with its yaw coefficients fitted to the free-running tests, the Nomoto design model
# fitted to that plant's own 10/10 zig-zag), scaled to the ship: every length by
# L_KVLCC2 / L_YULONG = 320 / 126 and every time by (L / U)_KVLCC2 / (L / U)_YULONG =
# (320 / 7.97) / (126 / 7.2) = 2.2943, so that the track, the guidance and the scored window are the
# default's in ship lengths and ship-length times (docs/compare.md, The validated plant):
#   shipmc experiment=kvlcc2_simman          (the gains tuned alike on this problem, tuning=kvlcc2_simman)
# The gear keeps the ship's own SIMMAN rate, 2.32 deg/s; the sea, sensors and autopilot are the default's.
defaults:
  - override /ship: kvlcc2_simman
  - override /track: sinusoid_kvlcc2
  - override /tuning: kvlcc2_simman
ship:
  rate_max_deg_s: 2.32
guidance:   # the paper's tanh gains made dimensionless on YULONG and put back on KVLCC2
  l0: 0.00118125     # 0.003 1/m x 126 / 320
  l1: 3.3208         # 3 m/s x 7.97 / 7.2
  l2: 0.0034869      # 0.008 rad/s / 2.2943
sim:
  duration: 1720.7   # 750 s x 2.2943
metrics:
  run_in: 344.1      # the default's 150 s x 2.2943
