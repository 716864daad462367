# ESO-BFTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 2; search ranges EsoBftsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 10.3 m, rudder travel 399 deg, 0/128 diverged. Trial 44; commit 62bc06f, 2026-12-25.
# Extra overrides: experiment=esso_osaka
anti_windup: true
c1: 0.0012592242933526562
tau: 13.70188030545343
w0: 0.035211729351887947
beta: 5897.146197165485
mu: 5.335417281754767e-08
eta: 1.4179418155715654e-07
