# backstepping (no ESO) tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 5.75 m, rudder travel 392.1 deg, 0/128 diverged. Trial 3; commit 2231687, 2026-12-24.
c1: 0.07026974925141707
tau: 3.6203412848086036
c2: 0.07130923811917965
k1: 1.9889490510284894e-09
