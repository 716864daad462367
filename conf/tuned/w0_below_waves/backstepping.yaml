# ESO-backstepping tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 4.16 m, rudder travel 384.5 deg, 0/128 diverged. Trial 83; commit 742fcea, 2026-12-24.
# The ESO's bandwidth searched only up to a third of the peak encounter frequency
c1: 0.06074641000256599
tau: 1.029430259063383
w0: 0.052571351500825106
c2: 0.08665449473223777
k1: 0.003260198443287394
