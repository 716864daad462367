# ESO-BFTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges EsoBftsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 20 deg and at most 30 reversals per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 2.17 m, rudder travel 18.71 deg, 0/128 diverged. Trial 15; commit d9e82bc, 2026-12-25.
# Extra overrides: waves=calm
anti_windup: true
c1: 0.01802971798821863
tau: 14.379484121526353
w0: 0.6461796441002954
beta: 530.8878466945529
mu: 8.080508662423662e-07
eta: 0.003616239763244057
