# backstepping (no ESO) tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 8.46 m, rudder travel 370.7 deg, 0/128 diverged. Trial 65; commit 98a2c68+changes, 2026-12-24.
# The ESO's bandwidth searched only up to a third of the peak encounter frequency
c1: 0.04218503961324955
tau: 5.339892946564995
c2: 1.5370952641912154
k1: 3.8635555586571377e-05
