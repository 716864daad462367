# ESO-BNTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges EsoBntsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 4.09 m, rudder travel 391.9 deg, 0/128 diverged. Trial 54; commit 742fcea, 2026-12-24.
anti_windup: true
c1: 0.04293079035820009
tau: 0.9284220363429105
w0: 0.13074853394198976
beta: 0.04120571146962431
k: 2.5907042001639924e-06
phi: 0.015189910498780337
