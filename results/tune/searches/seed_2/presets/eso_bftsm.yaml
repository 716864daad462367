# ESO-BFTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 2; search ranges EsoBftsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 4.13 m, rudder travel 395.2 deg, 0/128 diverged. Trial 95; commit 2ed78eb, 2026-12-24.
anti_windup: true
c1: 0.04210614201439226
tau: 1.3665956679535076
w0: 0.06335641209893933
beta: 19.706103142659458
mu: 9.966350085207398e-07
eta: 1.7337947488413374e-07
