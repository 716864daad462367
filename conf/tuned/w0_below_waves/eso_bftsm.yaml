# ESO-BFTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges EsoBftsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 5 m, rudder travel 398.5 deg, 0/128 diverged. Trial 98; commit 2231687, 2026-12-24.
# The ESO's bandwidth searched only up to a third of the peak encounter frequency
anti_windup: true
c1: 0.0645414048142914
tau: 11.760200517863376
w0: 0.08817472339752647
beta: 27.99770539747217
mu: 1.4111328071408093e-06
eta: 0.014360234624742872
