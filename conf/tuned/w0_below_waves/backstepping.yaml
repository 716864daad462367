# ESO-backstepping tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 5.11 m, rudder travel 383.5 deg, 0/128 diverged. Trial 12; commit 2231687, 2026-12-24.
# The ESO's bandwidth searched only up to a third of the peak encounter frequency
c1: 0.004048404669891816
tau: 2.910102018251368
w0: 0.27264653716530307
c2: 0.03876941888459792
k1: 0.0030700240317062797
