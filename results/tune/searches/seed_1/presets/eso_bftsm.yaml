# ESO-BFTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 1; search ranges EsoBftsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 4.28 m, rudder travel 344.9 deg, 0/128 diverged. Trial 81; commit 2ed78eb, 2026-12-24.
anti_windup: true
c1: 0.04225764681351894
tau: 0.672071110831307
w0: 0.08128971146853829
beta: 200.49108111895188
mu: 1.4512580231195548e-05
eta: 0.002480385685665212
