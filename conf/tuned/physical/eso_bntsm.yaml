# ESO-BNTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges EsoBntsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 1.46 m, rudder travel 389.5 deg, 0/128 diverged. Trial 117; commit 167b941, 2026-12-17.
anti_windup: true
c1: 0.14918962544573394
tau: 10.76987672288943
w0: 0.0704151009976781
beta: 0.04120571146962431
k: 5.947172731272373e-07
phi: 0.0057103186216747115
