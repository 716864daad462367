# ESO-backstepping tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 7.03 m, rudder travel 332.4 deg, 0/128 diverged. Trial 107; commit a3d4f72+changes, 2026-12-17.
c1: 0.03746827478371884
tau: 1.65573017925719
w0: 0.7283768240486453
c2: 0.0035221762887459275
k1: 0.0030700240317062797
