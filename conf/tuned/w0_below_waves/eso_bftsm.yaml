# ESO-BFTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges EsoBftsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 7.81 m, rudder travel 313.8 deg, 0/128 diverged. Trial 31; commit d6d3328, 2026-12-24.
# The ESO's bandwidth searched only up to a third of the peak encounter frequency
anti_windup: true
c1: 0.07025290195409256
tau: 11.760200517863376
w0: 0.20868811536132972
beta: 904.6137440525139
mu: 2.767178620704858e-07
eta: 0.014360234624742872
