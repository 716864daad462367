# ESO-backstepping tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 2; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 4.12 m, rudder travel 395.1 deg, 0/128 diverged. Trial 72; commit 2ed78eb, 2026-12-24.
c1: 0.0877372748074473
tau: 0.6782804933425363
w0: 0.16315540349574117
c2: 0.027217159855709966
k1: 0.00028554867531487623
