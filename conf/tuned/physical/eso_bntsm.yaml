# ESO-BNTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges EsoBntsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 8.18 m, rudder travel 393.8 deg, 0/128 diverged. Trial 80; commit 654da2c+changes, 2026-12-24.
anti_windup: true
c1: 0.049237745646705654
tau: 7.86563646943159
w0: 1.6522697019107961
beta: 0.04120571146962431
k: 2.1614547337295512e-05
phi: 0.0338140721213992
