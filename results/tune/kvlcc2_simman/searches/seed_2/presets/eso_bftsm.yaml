# ESO-BFTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 2; search ranges EsoBftsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 3.16 m, rudder travel 289.6 deg, 0/128 diverged. Trial 114; commit 53cc5ca, 2026-12-25.
# Extra overrides: experiment=kvlcc2_simman
anti_windup: true
c1: 0.0020324869396733444
tau: 6.034782921423535
w0: 0.07661254914888815
beta: 1750.6455957032729
mu: 2.620848909143765e-08
eta: 3.293748742811347e-08
