# ESO-BNTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges EsoBntsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 7.6 m, rudder travel 356.9 deg, 0/128 diverged. Trial 55; commit a3d4f72+changes, 2026-12-17.
anti_windup: true
c1: 0.08024153633820633
tau: 7.86563646943159
w0: 1.0156999648921978
beta: 0.04120571146962431
k: 2.578799046883682e-06
phi: 0.0004848587826742602
