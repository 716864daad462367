# backstepping (no ESO) tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 1; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 4.28 m, rudder travel 388.5 deg, 0/128 diverged. Trial 64; commit 2ed78eb, 2026-12-24.
c1: 0.03533454880848468
tau: 0.6294790701687829
c2: 0.45116502926163077
k1: 2.066476112225076e-07
