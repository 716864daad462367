# ESO-BFTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges EsoBftsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 7.59 m, rudder travel 311.1 deg, 0/128 diverged. Trial 96; commit d6d3328, 2026-12-24.
anti_windup: true
c1: 0.08696679281680152
tau: 11.760200517863376
w0: 0.9333757312232802
beta: 904.6137440525139
mu: 0.0001208237123006687
eta: 0.003616239763244057
