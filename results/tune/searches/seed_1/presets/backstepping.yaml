# ESO-backstepping tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 1; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 4.41 m, rudder travel 394.1 deg, 0/128 diverged. Trial 59; commit 2ed78eb, 2026-12-24.
c1: 0.04462066293500649
tau: 1.4097689793323465
w0: 0.24580606697486523
c2: 0.05277418889990271
k1: 3.501013718975285e-07
