# ESO-BFTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges EsoBftsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 1.58 m, rudder travel 373.6 deg, 0/128 diverged. Trial 83; commit 167b941, 2026-12-17.
anti_windup: true
c1: 0.10695643907663999
tau: 14.379484121526353
w0: 0.6461796441002954
beta: 530.8878466945529
mu: 8.080508662423662e-07
eta: 0.003616239763244057
