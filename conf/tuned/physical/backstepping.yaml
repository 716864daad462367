# ESO-backstepping tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 5.26 m, rudder travel 397.5 deg, 0/128 diverged. Trial 76; commit 2231687, 2026-12-24.
c1: 0.03746827478371884
tau: 4.7602977467915535
w0: 0.40238582569159953
c2: 0.09597842594939299
k1: 5.892166040162444e-07
