# backstepping tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 1.95 m, rudder travel 306.6 deg, 0/128 diverged. Trial 104; commit 167b941, 2026-12-17.
c1: 0.10660860858737053
tau: 12.377625145008421
c2: 0.07527334660982779
k1: 1.1069880883788869e-08
