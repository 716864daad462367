# ESO-BFTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 1; search ranges EsoBftsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 12.4 m, rudder travel 84.23 deg, 0/128 diverged. Trial 83; commit 62bc06f, 2026-12-25.
# Extra overrides: experiment=esso_osaka
anti_windup: true
c1: 0.020503584969983935
tau: 59.734801031943874
w0: 0.016681978599853327
beta: 4253.579610241268
mu: 7.4225507759129295e-09
eta: 2.3334764927179576e-08
