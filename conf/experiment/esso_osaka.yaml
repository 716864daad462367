# @package _global_
# The default problem on Esso Osaka's plant checked against its free-running trials
# (conf/ship/esso_osaka_full.yaml: the model's MMG with its hull coefficients fitted to the eight
# trials, Froude-scaled to 325 m; the Nomoto design model fitted to that plant's own 10/10 zig-zag),
# scaled to the ship as experiment=kvlcc2_simman is: every length by L_ESSO / L_YULONG = 325 / 126
# and every time by (L / U)_ESSO / (L / U)_YULONG = (325 / 4.1633) / (126 / 7.2) = 4.4607, so that
# the track, the guidance and the scored window are the default's in ship lengths and ship-length
# times (docs/compare.md, The validated plants):
#   shipmc experiment=esso_osaka          (the gains tuned alike on this problem, tuning=esso_osaka)
# Needs the measured data (../shared/data/esso_osaka/mmg, CC BY-NC-SA: read, not shipped). The sea,
# sensors and autopilot are the default's; the gear is a VLCC's, as KVLCC2's (2.32 deg/s).
defaults:
  - override /ship: esso_osaka_full
  - override /track: sinusoid_esso
  - override /tuning: esso_osaka
ship:
  rate_max_deg_s: 2.32
guidance:   # the paper's tanh gains made dimensionless on YULONG and put back on Esso Osaka
  l0: 0.00116308     # 0.003 1/m x 126 / 325
  l1: 1.734708       # 3 m/s x 4.1633 / 7.2
  l2: 0.00179342     # 0.008 rad/s / 4.4607
sim:
  duration: 3345.6   # 750 s x 4.4607
metrics:
  run_in: 669.1      # the default's 150 s x 4.4607
