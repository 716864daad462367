# ESO-backstepping tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 1.66 m, rudder travel 383.5 deg, 0/128 diverged. Trial 119; commit 167b941, 2026-12-17.
c1: 0.030094170872179606
tau: 6.862955482239985
w0: 0.40238582569159953
c2: 0.0013363868453483405
k1: 0.0012855833082004882
