# backstepping (no ESO) tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 8.46 m, rudder travel 384.2 deg, 0/128 diverged. Trial 57; commit 654da2c+changes, 2026-12-24.
c1: 0.04218503961324955
tau: 5.339892946564995
c2: 1.5370952641912154
k1: 3.523719814404046e-07
