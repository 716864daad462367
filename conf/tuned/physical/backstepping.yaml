# ESO-backstepping tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 6.92 m, rudder travel 386.2 deg, 0/128 diverged. Trial 109; commit d6d3328, 2026-12-24.
c1: 0.02237366782517182
tau: 2.1711020302354824
w0: 1.6331499695759562
c2: 0.00106053272381128
k1: 0.0030700240317062797
