# ESO-BFTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges EsoBftsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 4.58 m, rudder travel 369.7 deg, 0/128 diverged. Trial 121; commit 742fcea, 2026-12-24.
anti_windup: true
c1: 0.028241845539909292
tau: 2.6009848112701692
w0: 0.07103920593323278
beta: 16.811454629629313
mu: 8.080508662423662e-07
eta: 1.5907743623113582e-07
