# ESO-BNTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges EsoBntsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 5.14 m, rudder travel 377.7 deg, 0/128 diverged. Trial 64; commit 2231687, 2026-12-24.
anti_windup: true
c1: 0.04293079035820009
tau: 7.846910954324906
w0: 1.0156999648921978
beta: 0.007523759693484753
k: 2.5907042001639924e-06
phi: 0.0004848587826742602
